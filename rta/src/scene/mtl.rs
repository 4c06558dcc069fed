//! Wavefront MTL material libraries, read by rta itself (tobj's reader panics on a
//! colour line of fewer than three numbers), into tobj's `Material` so the OBJ reader
//! can hand them to tobj.
//!
//! Statements (one per line, `#` starts a comment):
//!
//! | statement | value |
//! |---|---|
//! | `newmtl NAME` | starts a material |
//! | `Ka`, `Kd`, `Ks`, `Ke`, `Tf` | a colour: `r g b`, or one number for a grey (the MTL spec: g and b default to r) |
//! | `Ns`, `Ni`, `d`, `Tr` | one number |
//! | `illum` | a whole number 0–10 |
//! | `map_*`, `bump`, `disp`, `decal`, `refl` | a texture file (recorded, not read: textures are not used) |
//!
//! Other statements are kept as tobj keeps them (`unknown_param`). Every error reads
//! `file.mtl:line:col: expected …, found "…"`.

use crate::error::quote;
use crate::Error;
use std::collections::HashMap;

/// The materials of a library and their index by name, as tobj wants them.
pub type Library = (Vec<tobj::Material>, HashMap<String, usize>);

/// Reads the MTL text `bytes` of the file `name`. Never panics, whatever the bytes.
pub fn parse(name: &str, bytes: &[u8]) -> Result<Library, Error> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let good = &bytes[..e.valid_up_to()];
        let line = 1 + good.iter().filter(|&&b| b == b'\n').count();
        Error::Input(format!("{name}:{line}: expected UTF-8 text, found a byte that is not"))
    })?;
    let mut materials: Vec<tobj::Material> = Vec::new();
    let mut index = HashMap::new();
    let mut current: Option<tobj::Material> = None;
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("");
        let Some(kw) = line.split_whitespace().next() else { continue };
        let col = |w: &str| w.as_ptr() as usize - raw.as_ptr() as usize + 1;
        let at = |w: &str, expected: &str| {
            Error::Input(format!(
                "{name}:{}:{}: expected {expected}, found {}",
                n + 1,
                col(w),
                quote(w)
            ))
        };
        let end = |expected: &str| {
            Error::Input(format!(
                "{name}:{}:{}: expected {expected} after {}, found the end of the line",
                n + 1,
                raw.trim_end().chars().count() + 1,
                quote(kw)
            ))
        };
        let args: Vec<&str> = line.split_whitespace().skip(1).collect();
        let rest = line.trim_start()[kw.len()..].trim();
        if kw == "newmtl" {
            if rest.is_empty() {
                return Err(end("a material name"));
            }
            if let Some(m) = current.take() {
                index.insert(m.name.clone(), materials.len());
                materials.push(m);
            }
            current = Some(tobj::Material { name: rest.to_owned(), ..tobj::Material::default() });
            continue;
        }
        let Some(m) = current.as_mut() else {
            return Err(at(kw, "\"newmtl NAME\" before the first statement of a material"));
        };
        let number = |w: &str, what: &str| -> Result<f64, Error> {
            w.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| at(w, what))
        };
        let one = |what: &str| -> Result<f64, Error> {
            let w = args.first().ok_or_else(|| end(what))?;
            if let Some(extra) = args.get(1) {
                return Err(at(extra, &format!("the end of the line after {}", quote(kw))));
            }
            number(w, what)
        };
        match kw {
            "Ka" | "Kd" | "Ks" | "Ke" | "Tf" => {
                const WHAT: &str = "a colour component (a number)";
                if args.first() == Some(&"spectral") || args.first() == Some(&"xyz") {
                    return Err(at(
                        args[0],
                        "r g b numbers (spectral and xyz colours are not read)",
                    ));
                }
                let v = args.iter().map(|w| number(w, WHAT)).collect::<Result<Vec<f64>, _>>()?;
                let c = match v.as_slice() {
                    [] => return Err(end("1 or 3 numbers")),
                    [g] => [*g; 3],
                    [r, g, b] => [*r, *g, *b],
                    [_, _] => return Err(end("a third colour component")),
                    _ => {
                        return Err(at(
                            args[3],
                            &format!("the end of the line after 3 numbers of {}", quote(kw)),
                        ))
                    }
                };
                match kw {
                    "Ka" => m.ambient = Some(c),
                    "Kd" => m.diffuse = Some(c),
                    "Ks" => m.specular = Some(c),
                    "Ke" => m.emissive = Some(c),
                    _ => {
                        m.unknown_param.insert(kw.to_owned(), rest.to_owned());
                    }
                }
            }
            "Ns" => m.shininess = Some(one("a shininess (a number)")?),
            "Ni" => m.optical_density = Some(one("a refractive index (a number)")?),
            "d" => m.dissolve = Some(one("a dissolve factor (a number)")?),
            "Tr" => {
                one("a transparency (a number)")?;
                m.unknown_param.insert(kw.to_owned(), rest.to_owned());
            }
            "illum" => {
                let w = args.first().ok_or_else(|| end("an illumination model number 0 to 10"))?;
                let i = w
                    .parse::<u8>()
                    .ok()
                    .filter(|i| *i <= 10)
                    .ok_or_else(|| at(w, "an illumination model number 0 to 10"))?;
                m.illumination_model = Some(i);
            }
            k if k.starts_with("map_") || matches!(k, "bump" | "disp" | "decal" | "refl") => {
                if rest.is_empty() {
                    return Err(end("a texture file name"));
                }
                m.unknown_param.insert(kw.to_owned(), rest.to_owned());
            }
            _ => {
                m.unknown_param.insert(kw.to_owned(), rest.to_owned());
            }
        }
    }
    if let Some(m) = current.take() {
        index.insert(m.name.clone(), materials.len());
        materials.push(m);
    }
    Ok((materials, index))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse("m.mtl", text.as_bytes()).err().map(|e| e.to_string()).unwrap_or_default()
    }

    #[test]
    fn a_short_colour_line_is_an_error_at_its_end_and_one_number_is_a_grey() {
        assert_eq!(
            err("newmtl a\nKd 0.5 0.2\n"),
            "m.mtl:2:11: expected a third colour component after \"Kd\", found the end of the line"
        );
        let (m, index) = parse("m.mtl", b"newmtl a\nKd 0.5\n").unwrap_or_default();
        assert_eq!(m[0].diffuse, Some([0.5; 3]));
        assert_eq!(index.get("a"), Some(&0));
    }

    #[test]
    fn bad_numbers_and_orphan_statements_are_located() {
        assert_eq!(
            err("newmtl a\n  Ns x\n"),
            "m.mtl:2:6: expected a shininess (a number), found \"x\""
        );
        assert_eq!(
            err("Kd 1 1 1\n"),
            "m.mtl:1:1: expected \"newmtl NAME\" before the first statement of a material, found \"Kd\""
        );
        assert_eq!(
            err("newmtl a\nillum 99\n"),
            "m.mtl:2:7: expected an illumination model number 0 to 10, found \"99\""
        );
    }
}
