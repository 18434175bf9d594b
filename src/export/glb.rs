//! Both stable states as a glTF 2.0 binary (`.glb`), written with the
//! gltf-json crate: one scene per state (`state_1`, `state_2`), one node
//! and mesh per part (triangles) and per actuator (a line). glTF is
//! metres and y-up: core (x, y, z) mm becomes (x, z, −y) / 1000.

use crate::build::Built;
use crate::states::StableState;
use glam::DVec3;
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};

fn to_gltf(v: DVec3) -> [f32; 3] {
    [
        (v.x / 1000.0) as f32,
        (v.z / 1000.0) as f32,
        (-v.y / 1000.0) as f32,
    ]
}

struct Writer {
    root: json::Root,
    bin: Vec<u8>,
    buffer: json::Index<json::Buffer>,
}

impl Writer {
    fn view(
        &mut self,
        bytes: &[u8],
        target: json::buffer::Target,
    ) -> json::Index<json::buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: self.buffer,
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: Some(Valid(target)),
        })
    }

    fn positions(&mut self, pts: &[[f32; 3]]) -> json::Index<json::Accessor> {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        let mut bytes = Vec::with_capacity(pts.len() * 12);
        for p in pts {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
                bytes.extend_from_slice(&p[k].to_le_bytes());
            }
        }
        let view = self.view(&bytes, json::buffer::Target::ArrayBuffer);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(pts.len()),
            component_type: Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32,
            )),
            extensions: None,
            extras: Default::default(),
            type_: Valid(json::accessor::Type::Vec3),
            min: Some(json::Value::from(lo.to_vec())),
            max: Some(json::Value::from(hi.to_vec())),
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn indices(&mut self, idx: &[u32]) -> json::Index<json::Accessor> {
        let bytes: Vec<u8> = idx.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes, json::buffer::Target::ElementArrayBuffer);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(idx.len()),
            component_type: Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::U32,
            )),
            extensions: None,
            extras: Default::default(),
            type_: Valid(json::accessor::Type::Scalar),
            min: None,
            max: None,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn node(
        &mut self,
        name: String,
        pts: &[[f32; 3]],
        idx: &[u32],
        mode: json::mesh::Mode,
    ) -> json::Index<json::Node> {
        let pos = self.positions(pts);
        let ind = self.indices(idx);
        let mut attributes = std::collections::BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), pos);
        let mesh = self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices: Some(ind),
                material: None,
                mode: Valid(mode),
                targets: None,
            }],
            weights: None,
        });
        self.root.push(json::Node {
            mesh: Some(mesh),
            name: Some(name),
            ..Default::default()
        })
    }

    fn state(&mut self, st: &StableState) -> json::Index<json::Scene> {
        let mut parts: Vec<&str> = st.faces.iter().map(|f| f.part.as_str()).collect();
        parts.sort();
        parts.dedup();
        let mut nodes = Vec::new();
        for part in parts {
            let (mut pts, mut idx) = (Vec::new(), Vec::new());
            for f in st.faces.iter().filter(|f| f.part == part) {
                let base = pts.len() as u32;
                pts.extend(f.vertices.iter().map(|v| to_gltf(*v)));
                // y-up with z → −y keeps the winding (a proper rotation).
                idx.extend(f.triangles.iter().flat_map(|t| t.map(|i| base + i)));
            }
            if idx.is_empty() {
                continue;
            }
            nodes.push(self.node(
                format!("{}.{part}", st.name),
                &pts,
                &idx,
                json::mesh::Mode::Triangles,
            ));
        }
        for (name, a, b) in &st.actuators {
            nodes.push(self.node(
                format!("{}.{name}", st.name),
                &[to_gltf(*a), to_gltf(*b)],
                &[0, 1],
                json::mesh::Mode::Lines,
            ));
        }
        self.root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: Some(st.name.clone()),
            nodes,
        })
    }
}

/// The `.glb` bytes.
pub fn to_bytes(built: &Built) -> Result<Vec<u8>, crate::Error> {
    let mut root = json::Root::default();
    let buffer = root.push(json::Buffer {
        byte_length: USize64(0),
        extensions: None,
        extras: Default::default(),
        name: None,
        uri: None,
    });
    root.asset = json::Asset {
        generator: Some(format!("cutfold {}", env!("CARGO_PKG_VERSION"))),
        version: "2.0".into(),
        ..Default::default()
    };
    let mut w = Writer {
        root,
        bin: Vec::new(),
        buffer,
    };
    let mut scenes = Vec::new();
    for st in &built.states {
        scenes.push(w.state(st));
    }
    w.root.scene = scenes.first().copied();
    while !w.bin.len().is_multiple_of(4) {
        w.bin.push(0);
    }
    w.root.buffers[0].byte_length = USize64::from(w.bin.len());
    let mut text = w
        .root
        .to_string()
        .map_err(|e| crate::Error::Write {
            path: format!("{}.glb", built.design.design.name),
            source: std::io::Error::other(e.to_string()),
        })?
        .into_bytes();
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    let total = 12 + 8 + text.len() + 8 + w.bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(w.bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&w.bin);
    Ok(out)
}
