//! Mesh files written in memory, one writer per format: binary and ASCII STL, OBJ, COLLADA.

/// The twelve triangles of the box [0, sx] x [0, sy] x [0, sz].
pub fn cuboid(s: [f64; 3]) -> Vec<[[f64; 3]; 3]> {
    let c = |i: usize| {
        [
            s[0] * (i & 1) as f64,
            s[1] * ((i >> 1) & 1) as f64,
            s[2] * ((i >> 2) & 1) as f64,
        ]
    };
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    quads
        .iter()
        .flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]])
        .collect()
}

pub fn binary_stl(triangles: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let mut out = vec![b' '; 80];
    out.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        out.extend([0f32; 3].iter().flat_map(|x| x.to_le_bytes()));
        for v in t {
            out.extend(v.iter().flat_map(|x| (*x as f32).to_le_bytes()));
        }
        out.extend([0u8; 2]);
    }
    out
}

pub fn ascii_stl(triangles: &[[[f64; 3]; 3]]) -> String {
    let mut out = String::from("solid test\n");
    for t in triangles {
        out.push_str("facet normal 0 0 0\nouter loop\n");
        for v in t {
            out.push_str(&format!("vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        out.push_str("endloop\nendfacet\n");
    }
    out + "endsolid test\n"
}

pub fn obj(triangles: &[[[f64; 3]; 3]]) -> String {
    let mut out = String::from("o test\n");
    for t in triangles {
        for v in t {
            out.push_str(&format!("v {} {} {}\n", v[0], v[1], v[2]));
        }
    }
    for i in 0..triangles.len() {
        out.push_str(&format!("f {} {} {}\n", 3 * i + 1, 3 * i + 2, 3 * i + 3));
    }
    out
}

pub fn dae(triangles: &[[[f64; 3]; 3]], unit: f64) -> String {
    let positions: Vec<String> = triangles
        .iter()
        .flatten()
        .map(|v| format!("{} {} {}", v[0], v[1], v[2]))
        .collect();
    let indices: Vec<String> = (0..3 * triangles.len()).map(|i| i.to_string()).collect();
    format!(
        r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit name="u" meter="{unit}"/><up_axis>Z_UP</up_axis></asset>
<library_geometries><geometry id="g" name="g"><mesh>
<source id="p"><float_array id="pa" count="{n3}">{positions}</float_array>
<technique_common><accessor source="#pa" count="{n}" stride="3">
<param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
</accessor></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="{t}"><input semantic="VERTEX" source="#v" offset="0"/><p>{indices}</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node>
</visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##,
        n = 3 * triangles.len(),
        n3 = 9 * triangles.len(),
        t = triangles.len(),
        positions = positions.join(" "),
        indices = indices.join(" "),
    )
}
