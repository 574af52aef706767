//! Fields that take one of two forms (a number, or an array or table of them), read with a
//! message that names both forms. serde's `untagged` enums say only "data did not match any
//! variant of untagged enum X", and accept unknown keys in their table form.

use std::fmt;
use std::marker::PhantomData;

use serde::de::value::{MapAccessDeserializer, SeqAccessDeserializer};
use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};

/// A number, or another form read from an array or a table.
#[derive(Debug, Clone, PartialEq)]
pub enum NumberOr<T> {
    /// A number (TOML integers read as numbers too).
    Number(f64),
    /// The array or table form.
    Other(T),
}

/// The form a [`NumberOr`] takes besides a number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// An array (`[1, 2, 3]`).
    Array,
    /// A table (`{ u = 0.1 }`).
    Table,
}

/// Reads a number or a `T` in `form`; `expecting` says both forms in the message for anything
/// else ("a number, or an array of numbers (one per row)").
///
/// ```
/// use nullspace_objectives::de::{Form, NumberOr, number_or};
/// #[derive(Debug)]
/// struct Weight(NumberOr<Vec<f64>>);
/// impl<'de> serde::Deserialize<'de> for Weight {
///     fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
///         number_or(d, Form::Array, "a number, or an array of numbers").map(Weight)
///     }
/// }
/// #[derive(serde::Deserialize, Debug)]
/// struct Entry { weight: Weight }
/// let one: Entry = toml::from_str("weight = 2").unwrap();
/// assert_eq!(one.weight.0, NumberOr::Number(2.0));
/// let err = toml::from_str::<Entry>("weight = \"x\"").unwrap_err().to_string();
/// assert!(err.contains("expected a number, or an array of numbers"), "{err}");
/// ```
pub fn number_or<'de, D, T>(
    deserializer: D,
    form: Form,
    expecting: &'static str,
) -> Result<NumberOr<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    deserializer.deserialize_any(NumberOrVisitor {
        form,
        expecting,
        other: PhantomData,
    })
}

struct NumberOrVisitor<T> {
    form: Form,
    expecting: &'static str,
    other: PhantomData<T>,
}

impl<'de, T: Deserialize<'de>> Visitor<'de> for NumberOrVisitor<T> {
    type Value = NumberOr<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.expecting)
    }

    fn visit_f64<E: de::Error>(self, x: f64) -> Result<Self::Value, E> {
        Ok(NumberOr::Number(x))
    }

    fn visit_i64<E: de::Error>(self, x: i64) -> Result<Self::Value, E> {
        Ok(NumberOr::Number(x as f64))
    }

    fn visit_u64<E: de::Error>(self, x: u64) -> Result<Self::Value, E> {
        Ok(NumberOr::Number(x as f64))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Self::Value, A::Error> {
        if self.form != Form::Array {
            return Err(de::Error::invalid_type(de::Unexpected::Seq, &self));
        }
        T::deserialize(SeqAccessDeserializer::new(seq)).map(NumberOr::Other)
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        if self.form != Form::Table {
            return Err(de::Error::invalid_type(de::Unexpected::Map, &self));
        }
        T::deserialize(MapAccessDeserializer::new(map)).map(NumberOr::Other)
    }
}

/// Reads a number, or an expression in quotes (`"2*pi/3"`).
pub fn number_or_text<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<NumberOr<String>, D::Error> {
    struct Text;
    impl Visitor<'_> for Text {
        type Value = NumberOr<String>;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a number, or an expression in quotes such as \"2*pi/3\"")
        }

        fn visit_f64<E: de::Error>(self, x: f64) -> Result<Self::Value, E> {
            Ok(NumberOr::Number(x))
        }

        fn visit_i64<E: de::Error>(self, x: i64) -> Result<Self::Value, E> {
            Ok(NumberOr::Number(x as f64))
        }

        fn visit_u64<E: de::Error>(self, x: u64) -> Result<Self::Value, E> {
            Ok(NumberOr::Number(x as f64))
        }

        fn visit_str<E: de::Error>(self, text: &str) -> Result<Self::Value, E> {
            Ok(NumberOr::Other(text.to_string()))
        }
    }
    deserializer.deserialize_any(Text)
}
