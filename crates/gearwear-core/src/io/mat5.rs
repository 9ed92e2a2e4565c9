//! MAT-file level 5 (MATLAB's `-v6` and `-v7` formats), read by hand after "MATLAB 7.3
//! MAT-File Format" (The MathWorks, *MAT-File Format*, R2024a, chapter 1: data elements, the
//! small data element format, miMATRIX sub-elements, miCOMPRESSED). zlib streams are inflated
//! by `miniz_oxide`.
//!
//! Every writer's files people bring are read: MATLAB's, SciPy's `savemat`, libmatio's
//! (Octave, LabVIEW's MAT export, acquisition front ends), either byte order, compressed or
//! not, with structs (nested, many fields), struct arrays, cell arrays, char, logical, sparse,
//! objects and empty elements (a libmatio file writes an empty struct field as an miMATRIX of
//! no bytes). A class the reader does not hold values of (function handles, MATLAB's opaque
//! objects, tables) is listed as `unsupported`, never fatal. Every length is checked against
//! the bytes there are: a damaged file gives a message, never a panic (proptest in
//! `tests/matlab.rs`).

use super::csv::RecordingError;

/// Deepest nesting of structs and cells read [-] (a damaged file cannot recurse without end).
const MAX_DEPTH: usize = 32;

/// Largest inflated size of one compressed variable [bytes] (a zip bomb gives a message).
const MAX_INFLATED: usize = 1 << 31;

/// Data types of the format (its table 1-1).
mod mi {
    pub const INT8: u32 = 1;
    pub const UINT8: u32 = 2;
    pub const INT16: u32 = 3;
    pub const UINT16: u32 = 4;
    pub const INT32: u32 = 5;
    pub const UINT32: u32 = 6;
    pub const SINGLE: u32 = 7;
    pub const DOUBLE: u32 = 9;
    pub const INT64: u32 = 12;
    pub const UINT64: u32 = 13;
    pub const MATRIX: u32 = 14;
    pub const COMPRESSED: u32 = 15;
    pub const UTF8: u32 = 16;
    pub const UTF16: u32 = 17;
    pub const UTF32: u32 = 18;
}

/// One variable read: its name, dimensions, MATLAB class, the real values of a numeric or
/// logical array (column-major), and the fields of a 1×1 struct or object, in file order.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Node {
    pub name: String,
    pub dims: Vec<usize>,
    pub class: &'static str,
    pub values: Option<Vec<f64>>,
    pub fields: Vec<Node>,
}

fn damaged(what: &str) -> RecordingError {
    RecordingError::Settings(format!("damaged MAT-file: {what}"))
}

/// A cursor over a level-5 byte stream of either byte order.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    big: bool,
}

/// One data element: its type and its bytes.
struct Element<'a> {
    kind: u32,
    data: &'a [u8],
}

impl<'a> Reader<'a> {
    fn new(bytes: &'a [u8], big: bool) -> Self {
        Self { bytes, pos: 0, big }
    }

    fn u32_at(&self, at: usize) -> Option<u32> {
        let b: [u8; 4] = self.bytes.get(at..at + 4)?.try_into().ok()?;
        Some(if self.big {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    }

    fn at_end(&self) -> bool {
        self.pos >= self.bytes.len()
    }

    /// The next element (the small format included); elements are padded to 8 bytes, a
    /// compressed one is not.
    fn next(&mut self) -> Result<Element<'a>, RecordingError> {
        let first = self
            .u32_at(self.pos)
            .ok_or_else(|| damaged("a data element is cut"))?;
        if first >> 16 != 0 {
            // small data element: type and size in one word, up to 4 bytes of data after it
            let (kind, n) = (first & 0xffff, (first >> 16) as usize);
            if n > 4 {
                return Err(damaged("a small data element longer than 4 bytes"));
            }
            let data = self
                .bytes
                .get(self.pos + 4..self.pos + 4 + n)
                .ok_or_else(|| damaged("a data element is cut"))?;
            self.pos += 8;
            return Ok(Element { kind, data });
        }
        let n = self
            .u32_at(self.pos + 4)
            .ok_or_else(|| damaged("a data element is cut"))? as usize;
        let start = self.pos + 8;
        let data = start
            .checked_add(n)
            .and_then(|end| self.bytes.get(start..end))
            .ok_or_else(|| damaged("a data element is longer than the file"))?;
        let padded = if first == mi::COMPRESSED {
            n
        } else {
            n.div_ceil(8) * 8
        };
        self.pos = start.saturating_add(padded);
        Ok(Element { kind: first, data })
    }
}

/// Size in bytes of one value of data type `kind`.
fn width(kind: u32) -> Option<usize> {
    Some(match kind {
        mi::INT8 | mi::UINT8 | mi::UTF8 => 1,
        mi::INT16 | mi::UINT16 | mi::UTF16 => 2,
        mi::INT32 | mi::UINT32 | mi::SINGLE | mi::UTF32 => 4,
        mi::DOUBLE | mi::INT64 | mi::UINT64 => 8,
        _ => return None,
    })
}

/// The values of a numeric data element as `f64`.
fn numbers(e: &Element, big: bool) -> Result<Vec<f64>, RecordingError> {
    let w = width(e.kind).ok_or_else(|| damaged("a numeric part of an unknown data type"))?;
    let word = |c: &[u8]| -> u64 {
        let mut b = [0u8; 8];
        if big {
            b[8 - w..].copy_from_slice(c);
            u64::from_be_bytes(b)
        } else {
            b[..w].copy_from_slice(c);
            u64::from_le_bytes(b)
        }
    };
    let shift = 64 - 8 * w as u32;
    Ok(e.data
        .chunks_exact(w)
        .map(|c| {
            let u = word(c);
            match e.kind {
                mi::INT8 | mi::INT16 | mi::INT32 | mi::INT64 => {
                    ((u << shift) as i64 >> shift) as f64
                }
                mi::SINGLE => f64::from(f32::from_bits(u as u32)),
                mi::DOUBLE => f64::from_bits(u),
                _ => u as f64,
            }
        })
        .collect())
}

/// The name of MATLAB array class `c` (the array flags' low byte, the format's table 1-3).
fn class_name(c: u8) -> &'static str {
    match c {
        1 => "cell",
        2 => "struct",
        3 => "object",
        4 => "char",
        5 => "sparse",
        6 => "double",
        7 => "single",
        8 => "int8",
        9 => "uint8",
        10 => "int16",
        11 => "uint16",
        12 => "int32",
        13 => "uint32",
        14 => "int64",
        15 => "uint64",
        _ => "unsupported",
    }
}

/// Text of an miINT8 name element (ASCII; NUL padding dropped).
fn text(e: &Element) -> String {
    String::from_utf8_lossy(e.data)
        .trim_end_matches('\0')
        .to_string()
}

/// An miMATRIX element's contents as a variable (`depth`: nesting level).
fn matrix(data: &[u8], big: bool, depth: usize) -> Result<Node, RecordingError> {
    if depth > MAX_DEPTH {
        return Err(damaged("structs or cells nested deeper than 32 levels"));
    }
    if data.is_empty() {
        // libmatio's empty field value: an empty double array
        return Ok(Node {
            name: String::new(),
            dims: vec![0, 0],
            class: "double",
            values: Some(Vec::new()),
            fields: Vec::new(),
        });
    }
    let mut r = Reader::new(data, big);
    let flags = numbers(&r.next()?, big)?;
    let word = *flags
        .first()
        .ok_or_else(|| damaged("an array without flags"))? as u32;
    let (class, complex, logical) = (word as u8, word & 0x800 != 0, word & 0x200 != 0);
    if matches!(class, 16 | 17) {
        // function handles and MATLAB's opaque objects (tables, strings, datetimes): listed,
        // their contents not read
        return Ok(unsupported(String::new()));
    }
    let dims: Vec<usize> = numbers(&r.next()?, big)?
        .iter()
        .map(|&d| if d >= 0.0 { d as usize } else { 0 })
        .collect();
    let name = text(&r.next()?);
    let count = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    let count = count.ok_or_else(|| damaged("array dimensions overflow"))?;
    let mut node = Node {
        name,
        dims,
        class: if logical {
            "logical"
        } else {
            class_name(class)
        },
        values: None,
        fields: Vec::new(),
    };
    match class {
        6..=15 if !complex => {
            let v = numbers(&r.next()?, big)?;
            if v.len() != count {
                return Err(damaged(&format!(
                    "`{}` holds {} of {count} values",
                    node.name,
                    v.len()
                )));
            }
            node.values = Some(v);
        }
        2 | 3 => node.fields = struct_fields(&mut r, class == 3, count, big, depth)?,
        1 => {
            // the cells are read (so a damaged one is found) but not listed
            for _ in 0..count {
                let e = r.next()?;
                if e.kind == mi::MATRIX {
                    matrix(e.data, big, depth + 1)?;
                }
            }
        }
        _ => {} // char, sparse, complex: listed with their class, no values
    }
    Ok(node)
}

fn unsupported(name: String) -> Node {
    Node {
        name,
        dims: vec![0, 0],
        class: "unsupported",
        values: None,
        fields: Vec::new(),
    }
}

/// The fields of a struct (or object: its class name first) of `count` elements; those of a
/// 1×1 one are kept, a struct array's are checked and dropped.
fn struct_fields(
    r: &mut Reader,
    object: bool,
    count: usize,
    big: bool,
    depth: usize,
) -> Result<Vec<Node>, RecordingError> {
    if object {
        r.next()?;
    }
    let len = *numbers(&r.next()?, big)?
        .first()
        .ok_or_else(|| damaged("a struct without its field name length"))? as usize;
    let names_el = r.next()?;
    let names: Vec<String> = if len == 0 {
        Vec::new()
    } else {
        names_el
            .data
            .chunks(len)
            .map(|c| {
                String::from_utf8_lossy(c)
                    .trim_end_matches('\0')
                    .to_string()
            })
            .collect()
    };
    let mut out = Vec::new();
    for i in 0..count {
        for n in &names {
            let e = r.next()?;
            if e.kind != mi::MATRIX {
                return Err(damaged(&format!("field `{n}` is not an array")));
            }
            let mut f = matrix(e.data, big, depth + 1)?;
            if count == 1 && i == 0 {
                f.name = n.clone();
                out.push(f);
            }
        }
    }
    Ok(out)
}

/// Inflates a compressed element (a zlib stream holding one more element).
fn inflate(data: &[u8]) -> Result<Vec<u8>, RecordingError> {
    miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(data, MAX_INFLATED).map_err(|e| {
        damaged(&format!(
            "a compressed variable cannot be inflated ({:?})",
            e.status
        ))
    })
}

/// The top-level variables of a level-5 file, in file order; a name written twice keeps its
/// first place and its last value (MATLAB's `load`).
pub(super) fn variables(bytes: &[u8]) -> Result<Vec<Node>, RecordingError> {
    if bytes.len() < 128 {
        return Err(damaged("shorter than its 128-byte header"));
    }
    let big = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => {
            return Err(damaged(
                "no byte-order mark (`IM` or `MI`) at the header's end",
            ));
        }
    };
    let mut r = Reader::new(&bytes[128..], big);
    let mut out: Vec<Node> = Vec::new();
    while !r.at_end() {
        // a few bytes of padding after the last element end the file
        if r.bytes.len() - r.pos < 8 {
            break;
        }
        let e = r.next()?;
        let node = match e.kind {
            mi::MATRIX => matrix(e.data, big, 0)?,
            mi::COMPRESSED => {
                let inner = inflate(e.data)?;
                let mut ir = Reader::new(&inner, big);
                let e = ir.next()?;
                if e.kind != mi::MATRIX {
                    continue;
                }
                matrix(e.data, big, 0)?
            }
            _ => continue, // not a variable (e.g. a subsystem's bookkeeping)
        };
        match out.iter_mut().find(|v| v.name == node.name) {
            Some(v) => *v = node,
            None => out.push(node),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hand-written little- or big-endian file: one 1×3 int16 vector `a` = [-2, 0, 7] in
    /// the small format's neighbours, a 1×1 double `fs` written twice (2, then 5).
    fn file(big: bool) -> Vec<u8> {
        let w = |v: u32| {
            if big {
                v.to_be_bytes()
            } else {
                v.to_le_bytes()
            }
        };
        let mut f = vec![b' '; 116];
        f[..19].copy_from_slice(b"MATLAB 5.0 MAT-file");
        f.extend([0u8; 8]);
        f.extend(if big { [0x01, 0x00] } else { [0x00, 0x01] });
        f.extend(if big { *b"MI" } else { *b"IM" });
        let elem = |kind: u32, data: &[u8]| {
            let mut e = Vec::new();
            e.extend(w(kind));
            e.extend(w(data.len() as u32));
            e.extend(data);
            while e.len() % 8 != 0 {
                e.push(0);
            }
            e
        };
        let matrix = |class: u32, dims: [u32; 2], name: &str, values: Vec<u8>, kind: u32| {
            let mut m = elem(mi::UINT32, &[w(class), w(0)].concat());
            m.extend(elem(mi::INT32, &[w(dims[0]), w(dims[1])].concat()));
            m.extend(elem(mi::INT8, name.as_bytes()));
            m.extend(elem(kind, &values));
            elem(mi::MATRIX, &m)
        };
        let i16s: Vec<u8> = [-2i16, 0, 7]
            .iter()
            .flat_map(|v| {
                if big {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                }
            })
            .collect();
        let dbl = |x: f64| {
            (if big {
                x.to_be_bytes()
            } else {
                x.to_le_bytes()
            })
            .to_vec()
        };
        f.extend(matrix(6, [1, 1], "fs", dbl(2.0), mi::DOUBLE));
        f.extend(matrix(6, [1, 3], "a", i16s, mi::INT16));
        f.extend(matrix(6, [1, 1], "fs", dbl(5.0), mi::DOUBLE));
        f
    }

    #[test]
    fn both_byte_orders_read_and_the_last_of_a_name_written_twice_wins() {
        for big in [false, true] {
            let v = variables(&file(big)).unwrap();
            assert_eq!(v.len(), 2, "big endian {big}");
            assert_eq!(
                (v[0].name.as_str(), v[0].values.as_deref()),
                ("fs", Some(&[5.0][..]))
            );
            assert_eq!(v[1].values.as_deref(), Some(&[-2.0, 0.0, 7.0][..]));
            assert_eq!(v[1].dims, [1, 3]);
        }
    }

    #[test]
    fn every_cut_of_a_file_is_a_message() {
        let f = file(false);
        for n in 0..f.len() {
            let _ = variables(&f[..n]); // no panic
        }
        assert!(variables(&f[..140]).is_err());
    }
}
