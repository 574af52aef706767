//! Measures how deep a URDF may nest before urdf-rs overflows a thread stack, which is how
//! `MAX_XML_DEPTH` was chosen. It calls urdf-rs directly, bypassing nullspace's depth check.
//!
//! `cargo run -p nullspace-kinematics --example xml_depth_probe -- DEPTH [STACK_KIB]` prints
//! `parsed DEPTH` or dies with a stack overflow; bisect DEPTH to find the limit (about 1250 levels in all on a
//! 2048 KiB stack in the dev profile with urdf-rs 0.10).

fn main() {
    let mut args = std::env::args().skip(1);
    let depth: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let stack_kib: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(2048);
    let text = format!(
        r#"<robot name="r"><link name="a"><visual><geometry><box size="1 1 1"/></geometry>{}{}</visual></link></robot>"#,
        "<u>".repeat(depth),
        "</u>".repeat(depth)
    );
    let parsed = std::thread::Builder::new()
        .stack_size(stack_kib << 10)
        .spawn(move || urdf_rs::read_from_string(&text).is_ok())
        .expect("spawn the probe thread")
        .join()
        .expect("the probe thread panicked");
    println!("parsed {depth}: {parsed}");
}
