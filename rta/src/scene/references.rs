//! What a scene file refers to that the scene database does not keep: the mesh files
//! behind mesh objects (with the placement the file gave them), the sky image and the
//! camera's up vector. The database holds the triangles and the pixels; a writer needs
//! the references to write a scene that refers to the same files (`rta convert`).

use glam::DVec3;
use std::ops::Range;
use std::path::{Component, Path, PathBuf};

/// A scene file's references, filled by the loader of a format that has them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct References {
    /// The `up` the camera was given, when it was (else the thesis's zenith rule).
    pub camera_up: Option<DVec3>,
    /// The sky image file, as it was read (the scene's directory joined).
    pub sky_file: Option<PathBuf>,
    /// The mesh files, in object order.
    pub meshes: Vec<MeshRef>,
}

/// One mesh file placed in a scene: `translate · rotate · scale · up` (the TOML
/// format's object transform, [`super::import::placement`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MeshRef {
    /// The file, as it was read (the scene's directory joined).
    pub file: PathBuf,
    /// The file is y-up (turned to z-up before the transform).
    pub y_up: bool,
    /// Translation.
    pub translate: DVec3,
    /// Rotation, degrees about x, y, z.
    pub rotate: DVec3,
    /// Scale per axis.
    pub scale: DVec3,
    /// The scene gave the mesh a material, replacing the file's own.
    pub material: bool,
    /// The scene objects the file became (one per part).
    pub objects: Range<usize>,
}

impl References {
    /// The mesh reference whose objects include object `n`.
    pub fn mesh_of(&self, n: usize) -> Option<&MeshRef> {
        self.meshes.iter().find(|m| m.objects.contains(&n))
    }
}

/// `file` as a path relative to the directory `base`, so that a scene written in
/// `base` finds it (both made absolute first); the absolute path when the two share
/// nothing below the root (a relative path would climb to `/` and break as soon as
/// either moves), and `file` itself when either cannot be resolved.
pub fn relative_to(file: &Path, base: &Path) -> PathBuf {
    let (Ok(file_abs), Ok(base_abs)) = (std::path::absolute(file), std::path::absolute(base))
    else {
        return file.to_path_buf();
    };
    let (file_abs, base_abs) = (normalize(&file_abs), normalize(&base_abs));
    let f: Vec<Component> = file_abs.components().collect();
    let b: Vec<Component> = base_abs.components().collect();
    let common = f.iter().zip(&b).take_while(|(x, y)| x == y).count();
    if common <= 1 {
        return file_abs;
    }
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &f[common..] {
        out.push(c.as_os_str());
    }
    out
}

/// `p` with `.` and `dir/..` removed lexically (symbolic links are not followed: the
/// scene names the path it names).
fn normalize(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_rebased_on_the_directory_of_the_new_scene() {
        assert_eq!(
            relative_to(Path::new("/a/scenes/../tests/data/bunny.obj"), Path::new("/a/out/x")),
            Path::new("../../tests/data/bunny.obj")
        );
        assert_eq!(relative_to(Path::new("/a/b/c.obj"), Path::new("/a/b")), Path::new("c.obj"));
        assert_eq!(
            relative_to(Path::new("/a/b/c.obj"), Path::new("/tmp")),
            Path::new("/a/b/c.obj")
        );
    }
}
