//! A checked walk over a TOML table: every read names its field, and [`Fields::finish`]
//! rejects the fields nobody read. Every error also carries the line and column of the value
//! (or key) at fault, from the spans of toml's own parse of the same text.

use glam::Vec3;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;
use toml::Value;
use toml::de::{DeTable, DeValue};

use crate::error::{ErrorKind, LoadError, Location};

/// Where the values of one table sit in the text: toml's spanned parse of the same table.
#[derive(Clone)]
pub struct Spans<'a> {
    /// The whole file.
    pub text: &'a str,
    /// The spanned table (`None` where the spanned parse has no such table).
    pub table: Option<&'a DeTable<'a>>,
    /// The table's own span (its header, or its first key).
    pub span: Option<Range<usize>>,
}

impl<'a> Spans<'a> {
    fn location(&self, span: &Range<usize>) -> Option<Location> {
        Some(Location::of_offset(self.text, span.start))
    }

    fn value(&self, key: &str) -> Option<&'a Spanned<DeValue<'a>>> {
        self.table?.get(key)
    }

    /// The location of `key`'s value; for "unknown field", of the key itself; for a missing
    /// field, of the table.
    fn of(&self, key: &str, at_key: bool) -> Option<Location> {
        let table = self.table?;
        match table.get_key_value(key) {
            Some((k, _)) if at_key => self.location(&k.span()),
            Some((_, v)) => self.location(&v.span()),
            None => self.span.as_ref().and_then(|s| self.location(s)),
        }
    }

    fn child(&self, key: &str) -> Spans<'a> {
        let v = self.value(key);
        let table = match v.map(|v| v.get_ref()) {
            Some(DeValue::Table(t)) => Some(t),
            _ => None,
        };
        Spans { text: self.text, table, span: v.map(|v| v.span()) }
    }

    fn element(&self, key: &str, i: usize) -> Spans<'a> {
        let e = match self.value(key).map(|v| v.get_ref()) {
            Some(DeValue::Array(a)) => a.get(i),
            _ => None,
        };
        let table = match e.map(|v| v.get_ref()) {
            Some(DeValue::Table(t)) => Some(t),
            _ => None,
        };
        Spans { text: self.text, table, span: e.map(|v| v.span()) }
    }
}

/// One TOML table being read, with its path in the file (`light[2]`, `object[0].material`).
pub struct Fields<'a> {
    table: &'a toml::Table,
    spans: Spans<'a>,
    path: String,
    file: &'a Path,
    used: Vec<&'a str>,
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

impl<'a> Fields<'a> {
    /// Starts reading `table`, found at `path` in `file`, its values at `spans`.
    pub fn new(table: &'a toml::Table, spans: Spans<'a>, path: impl Into<String>, file: &'a Path) -> Fields<'a> {
        Fields { table, spans, path: path.into(), file, used: Vec::new() }
    }

    /// The full name of a field of this table.
    pub fn place(&self, key: &str) -> String {
        if self.path.is_empty() { key.to_string() } else { format!("{}.{key}", self.path) }
    }

    /// An error about `key`, at its value (or, when it is missing, at the table).
    pub fn error(&self, key: &str, reason: impl Into<String>) -> LoadError {
        LoadError::new(self.file, ErrorKind::Field, self.place(key), reason).at(self.spans.of(key, false))
    }

    /// The line and column of `key`'s value (of the table when it is missing).
    pub fn location(&self, key: &str) -> Option<Location> {
        self.spans.of(key, false)
    }

    /// True when the field is present (does not mark it read).
    pub fn has(&self, key: &str) -> bool {
        self.table.contains_key(key)
    }

    fn get(&mut self, key: &'a str) -> Option<&'a Value> {
        let v = self.table.get(key)?;
        self.used.push(key);
        Some(v)
    }

    /// A number, finite also once rounded to `f32`, kept in `f64`.
    fn number_f64(&self, key: &str, v: &Value) -> Result<f64, LoadError> {
        let x = match v {
            Value::Integer(i) => *i as f64,
            Value::Float(f) => *f,
            other => return Err(self.error(key, format!("expected a number, found {}", type_name(other)))),
        };
        if !(x as f32).is_finite() {
            return Err(self.error(key, format!("{x} is not a finite number")));
        }
        Ok(x)
    }

    fn number(&self, key: &str, v: &Value) -> Result<f32, LoadError> {
        self.number_f64(key, v).map(|x| x as f32)
    }

    /// A number (integer or float, finite).
    pub fn f32(&mut self, key: &'a str) -> Result<Option<f32>, LoadError> {
        match self.get(key) {
            None => Ok(None),
            Some(v) => self.number(key, v).map(Some),
        }
    }

    /// An array of `N` numbers.
    pub fn array<const N: usize>(&mut self, key: &'a str) -> Result<Option<[f32; N]>, LoadError> {
        Ok(self.array_f64::<N>(key)?.map(|a| a.map(|x| x as f32)))
    }

    /// A vector `[x, y, z]` kept in `f64` (a translation, exact far from the origin).
    pub fn dvec3(&mut self, key: &'a str) -> Result<Option<glam::DVec3>, LoadError> {
        Ok(self.array_f64::<3>(key)?.map(glam::DVec3::from))
    }

    /// An array of `N` numbers, in `f64`.
    fn array_f64<const N: usize>(&mut self, key: &'a str) -> Result<Option<[f64; N]>, LoadError> {
        let Some(v) = self.get(key) else { return Ok(None) };
        let Value::Array(a) = v else {
            return Err(self.error(key, format!("expected an array of {N} numbers, found {}", type_name(v))));
        };
        if a.len() != N {
            return Err(self.error(key, format!("expected an array of {N} numbers, found {} elements", a.len())));
        }
        let mut out = [0.0; N];
        for (o, x) in out.iter_mut().zip(a) {
            *o = self.number_f64(key, x)?;
        }
        Ok(Some(out))
    }

    /// A vector `[x, y, z]`.
    pub fn vec3(&mut self, key: &'a str) -> Result<Option<Vec3>, LoadError> {
        Ok(self.array::<3>(key)?.map(Vec3::from))
    }

    /// A colour `[r, g, b]`, each component ≥ 0.
    pub fn color(&mut self, key: &'a str) -> Result<Option<Vec3>, LoadError> {
        let c = self.vec3(key)?;
        if let Some(c) = c
            && c.min_element() < 0.0
        {
            return Err(self.error(key, format!("colour {c} has a negative component")));
        }
        Ok(c)
    }

    /// A number or `[x, y, z]`.
    pub fn number_or_vec3(&mut self, key: &'a str) -> Result<Option<Vec3>, LoadError> {
        match self.table.get(key) {
            Some(Value::Array(_)) => self.vec3(key),
            Some(_) => Ok(self.f32(key)?.map(Vec3::splat)),
            None => Ok(None),
        }
    }

    /// A non-negative integer no larger than `max`.
    pub fn uint(&mut self, key: &'a str, max: u32) -> Result<Option<u32>, LoadError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Integer(i)) if (0..=max as i64).contains(i) => Ok(Some(*i as u32)),
            Some(Value::Integer(i)) => Err(self.error(key, format!("{i} is not in 0..={max}"))),
            Some(v) => Err(self.error(key, format!("expected an integer, found {}", type_name(v)))),
        }
    }

    /// A boolean.
    pub fn bool(&mut self, key: &'a str) -> Result<Option<bool>, LoadError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Boolean(b)) => Ok(Some(*b)),
            Some(v) => Err(self.error(key, format!("expected true or false, found {}", type_name(v)))),
        }
    }

    /// A string.
    pub fn string(&mut self, key: &'a str) -> Result<Option<&'a str>, LoadError> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(v) => Err(self.error(key, format!("expected a string, found {}", type_name(v)))),
        }
    }

    /// An array of strings.
    pub fn strings(&mut self, key: &'a str) -> Result<Option<Vec<&'a str>>, LoadError> {
        let Some(v) = self.get(key) else { return Ok(None) };
        let Value::Array(a) = v else {
            return Err(self.error(key, format!("expected an array of strings, found {}", type_name(v))));
        };
        let mut out = Vec::with_capacity(a.len());
        for x in a {
            match x {
                Value::String(s) => out.push(s.as_str()),
                other => {
                    return Err(
                        self.error(key, format!("expected an array of strings, found {} in it", type_name(other)))
                    );
                }
            }
        }
        Ok(Some(out))
    }

    /// One of `choices` (a string).
    pub fn choice<T: Copy>(&mut self, key: &'a str, choices: &[(&str, T)]) -> Result<Option<T>, LoadError> {
        let Some(s) = self.string(key)? else { return Ok(None) };
        match choices.iter().find(|c| c.0 == s) {
            Some(c) => Ok(Some(c.1)),
            None => {
                let names: Vec<String> = choices.iter().map(|c| format!("\"{}\"", c.0)).collect();
                Err(self.error(key, format!("\"{s}\" is not one of {}", names.join(", "))))
            }
        }
    }

    /// A sub-table.
    pub fn table(&mut self, key: &'a str) -> Result<Option<Fields<'a>>, LoadError> {
        let place = self.place(key);
        match self.get(key) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(Fields::new(t, self.spans.child(key), place, self.file))),
            Some(v) => Err(self.error(key, format!("expected a table, found {}", type_name(v)))),
        }
    }

    /// An array of tables (`[[light]]`), each named `key[i]`.
    pub fn tables(&mut self, key: &'a str) -> Result<Vec<Fields<'a>>, LoadError> {
        let place = self.place(key);
        match self.get(key) {
            None => Ok(Vec::new()),
            Some(Value::Array(a)) => a
                .iter()
                .enumerate()
                .map(|(i, v)| match v {
                    Value::Table(t) => {
                        Ok(Fields::new(t, self.spans.element(key, i), format!("{place}[{i}]"), self.file))
                    }
                    other => Err(self.error(key, format!("element {i}: expected a table, found {}", type_name(other)))),
                })
                .collect(),
            Some(v) => Err(self.error(key, format!("expected an array of tables ([[{key}]]), found {}", type_name(v)))),
        }
    }

    /// Fails on the first field that was not read: an unknown field.
    pub fn finish(self) -> Result<(), LoadError> {
        let mut keys: Vec<&String> = self.table.keys().filter(|k| !self.used.contains(&k.as_str())).collect();
        keys.sort();
        match keys.first() {
            None => Ok(()),
            Some(k) => {
                Err(LoadError::new(self.file, ErrorKind::Field, self.place(k), "unknown field")
                    .at(self.spans.of(k, true)))
            }
        }
    }
}
