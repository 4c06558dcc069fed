//! `--max-objects` for the TOML, OBJ and glTF loaders (the `.rta` reader's is in
//! `bad_input.rs`): a scene over the limit is refused, before its objects are built,
//! with a message that names the count, the limit and the flag; at the limit it loads.

use crate::support::{rta_command, scratch, write};
use rta::scene::{load_bytes, Limits};

fn limit(max_objects: u64) -> Limits {
    Limits { max_bytes: 1 << 20, max_objects, ..Limits::default() }
}

const TOML_SCENE: &str = "[camera]
position = [0, -5, 1]
look_at = [0, 0, 1]
fov = 40

[[object]]
kind = \"sphere\"
centre = [0, 0, 1]
radius = 1

[[object]]
kind = \"sphere\"
centre = [2, 0, 1]
radius = 0.5

[[light]]
position = [3, -3, 5]
intensity = [20, 20, 20]
";

#[test]
fn toml_counts_objects_and_lights_against_max_objects() {
    let err = load_bytes("s.toml", TOML_SCENE.as_bytes(), &limit(2))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert_eq!(
        err,
        "s.toml:16:1: 3 objects and lights or more, over the limit of 2 (raise it with --max-objects)"
    );
    let err = load_bytes("s.toml", TOML_SCENE.as_bytes(), &limit(1))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert_eq!(
        err,
        "s.toml:11:1: 2 objects and lights or more, over the limit of 1 (raise it with --max-objects)"
    );
    let scene = load_bytes("s.toml", TOML_SCENE.as_bytes(), &limit(3)).unwrap_or_default();
    assert_eq!((scene.objects.len(), scene.lamps.len()), (2, 1));
}

#[test]
fn toml_limit_through_the_command_line_exits_with_2() {
    let dir = scratch("object_limits");
    let scene = write(&dir, "three.toml", TOML_SCENE);
    let o = rta_command(["check", scene.as_str(), "--max-objects", "2"])
        .output()
        .unwrap_or_else(|e| panic!("cannot start rta: {e}"));
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        format!("rta: {scene}:16:1: 3 objects and lights or more, over the limit of 2 (raise it with --max-objects)\n")
    );
    let o = rta_command(["check", scene.as_str(), "--max-objects", "3"])
        .output()
        .unwrap_or_else(|e| panic!("cannot start rta: {e}"));
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn obj_counts_triangles_against_max_objects() {
    // A quad and a pentagon: triangulated as fans, 2 + 3 triangles.
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf 1 2 3 4\nf 1 2 3 5 4\n";
    let err = load_bytes("m.obj", obj.as_bytes(), &limit(4))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert_eq!(err, "m.obj:7:1: this face brings the scene over the limit of 4 objects and triangles (raise it with --max-objects)");
    assert!(load_bytes("m.obj", obj.as_bytes(), &limit(5)).is_ok());
}

/// A glTF whose `levels` levels of two nodes each have both nodes of the next level as
/// children: the mesh at the bottom, `prims` primitives of one triangle, is instanced
/// 2^levels times, from a file of a few kilobytes.
fn shared_nodes_gltf(levels: usize, prims: usize) -> String {
    let mut nodes = Vec::new();
    for k in 0..levels {
        let (a, b) = (2 * k + 2, 2 * k + 3);
        let children = if k + 1 < levels {
            format!("\"children\": [{a}, {b}]")
        } else {
            "\"mesh\": 0".to_owned()
        };
        nodes.push(format!("{{ {children} }}"));
        nodes.push(format!("{{ {children} }}"));
    }
    format!(
        r#"{{ "scene": 0, "scenes": [{{ "nodes": [0, 1] }}], "nodes": [{}],
  "meshes": [{{ "primitives": [{}] }}],
  "buffers": [{{ "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA", "byteLength": 36 }}],
  "bufferViews": [{{ "buffer": 0, "byteOffset": 0, "byteLength": 36, "target": 34962 }}],
  "accessors": [{{ "bufferView": 0, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "VEC3", "max": [1.0, 1.0, 0.0], "min": [0.0, 0.0, 0.0] }}],
  "asset": {{ "version": "2.0" }} }}"#,
        nodes.join(", "),
        vec![r#"{ "attributes": { "POSITION": 0 } }"#; prims].join(", ")
    )
}

#[test]
fn gltf_counts_triangles_over_every_node_instance() {
    let gltf = shared_nodes_gltf(12, 1); // 2^12 = 4096 instances of one triangle
    let err = load_bytes("m.gltf", gltf.as_bytes(), &limit(1000))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert_eq!(
        err,
        "m.gltf: meshes[0].primitives[0]: the scene would have 1001 triangles and lamps or more, over the limit of 1000 objects (raise it with --max-objects)"
    );
    let scene = load_bytes("m.gltf", gltf.as_bytes(), &limit(4096)).unwrap_or_default();
    assert_eq!(scene.objects.len(), 4096, "one mesh object per instance");
    // The default limit stops 2^19 instances of 1000 triangles (a 40 KB file, 5e8
    // triangles) after 1000 instances, long before the memory is full.
    let bomb = shared_nodes_gltf(19, 1000);
    let err = rta::scene::gltf::parse("bomb.gltf", bomb.as_bytes(), None)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        err.contains("over the limit of 1000000 objects (raise it with --max-objects)"),
        "{err}"
    );
}
