//! The meshes of the hull tests, as vertices and triangles: a convex prism and a non-convex U.

/// An octagonal prism (convex) and a U of three boxes (not convex), as vertices and triangles.
pub fn octagonal_prism() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut vertices = Vec::new();
    for z in [0.0, 0.3] {
        for k in 0..8 {
            let a = std::f64::consts::TAU * k as f64 / 8.0;
            vertices.push([0.05 * a.cos(), 0.05 * a.sin(), z]);
        }
    }
    let mut triangles = Vec::new();
    for i in 1..7 {
        triangles.push([0, i + 1, i]);
        triangles.push([8, 8 + i, 9 + i]);
    }
    for i in 0..8 {
        let j = (i + 1) % 8;
        triangles.push([i, j, 8 + j]);
        triangles.push([i, 8 + j, 8 + i]);
    }
    (vertices, triangles)
}

pub fn cuboid(lo: [f64; 3], hi: [f64; 3], first: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let v = (0..8)
        .map(|i| {
            [
                if i & 1 == 0 { lo[0] } else { hi[0] },
                if i & 2 == 0 { lo[1] } else { hi[1] },
                if i & 4 == 0 { lo[2] } else { hi[2] },
            ]
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let t = quads
        .iter()
        .flat_map(|q| {
            [
                [q[0] + first, q[1] + first, q[2] + first],
                [q[0] + first, q[2] + first, q[3] + first],
            ]
        })
        .collect();
    (v, t)
}

/// The boxes of the U: a palm and two fingers.
pub const U_BOXES: [([f64; 3], [f64; 3]); 3] = [
    ([-0.04, -0.05, 0.0], [0.04, 0.05, 0.06]),
    ([-0.02, -0.05, 0.06], [0.02, -0.03, 0.14]),
    ([-0.02, 0.03, 0.06], [0.02, 0.05, 0.14]),
];

/// A gripper-like U (three closed boxes).
pub fn u_shape() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (lo, hi) in U_BOXES {
        let (v, t) = cuboid(lo, hi, vertices.len() as u32);
        vertices.extend(v);
        triangles.extend(t);
    }
    (vertices, triangles)
}
