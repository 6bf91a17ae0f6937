//! Errors in scene files: each names the file, the item and the field, with
//! line and column where the parser has them.

use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct SceneError {
    pub path: PathBuf,
    /// 1-based line and column.
    pub position: Option<(u32, u32)>,
    /// e.g. "obstacle `star`", "\[task\]".
    pub item: Option<String>,
    pub field: Option<String>,
    pub message: String,
}

impl SceneError {
    pub fn new(path: &Path, message: impl Into<String>) -> Self {
        Self {
            path: path.to_path_buf(),
            position: None,
            item: None,
            field: None,
            message: message.into(),
        }
    }

    /// Place the error at a byte offset of the file's text.
    pub fn at(mut self, text: &str, offset: Option<usize>) -> Self {
        if let Some(offset) = offset {
            let (line, column) = line_column(text, offset);
            self.position = Some((line as u32, column as u32));
        }
        self
    }

    /// A TOML parse or layout error of `text` (read from `path`), placed at
    /// its line and column with the item and field that contain it.
    pub fn from_toml(e: &toml::de::Error, text: &str, path: &Path) -> Self {
        let offset = e.span().map(|s| s.start);
        let mut err = SceneError::new(path, e.message().trim_end().to_string()).at(text, offset);
        if let Some(offset) = offset {
            (err.item, err.field) = locate(text, offset);
        }
        // serde names a missing field only in its message.
        if let Some(rest) = e.message().strip_prefix("missing field `") {
            err.field = rest.split('`').next().map(str::to_string);
        }
        err
    }

    pub fn item(mut self, item: impl Into<String>) -> Self {
        self.item = Some(item.into());
        self
    }

    pub fn field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }

    fn render(&self) -> String {
        let mut s = self.path.display().to_string();
        if let Some((l, c)) = self.position {
            s += &format!(":{l}:{c}");
        }
        s += ": ";
        match (&self.item, &self.field) {
            (Some(i), Some(f)) => s += &format!("{i}, field `{f}`: "),
            (Some(i), None) => s += &format!("{i}: "),
            (None, Some(f)) => s += &format!("field `{f}`: "),
            (None, None) => {}
        }
        s + &self.message
    }
}

/// 1-based line and column (in characters) of a byte offset.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..text.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The item and field of a scene file that contain the byte `offset`, read
/// from a spanned parse of the text: used to name them in errors that the
/// typed parser reports by position only (a missing field, an unknown shape).
pub fn locate(text: &str, offset: usize) -> (Option<String>, Option<String>) {
    use toml::de::{DeTable, DeValue};
    let Ok(doc) = DeTable::parse(text) else {
        return (None, None);
    };
    let contains = |span: std::ops::Range<usize>| {
        span.start <= offset && offset < span.end.max(span.start + 1)
    };
    let inner_key = |table: &DeTable<'_>| {
        table
            .iter()
            .find(|(k, v)| contains(v.span()) || contains(k.span()))
            .map(|(k, _)| k.get_ref().to_string())
    };
    for (key, value) in doc.get_ref().iter() {
        let key_name = key.get_ref().to_string();
        match value.get_ref() {
            DeValue::Array(items) if key_name == "obstacles" => {
                for (i, item) in items.iter().enumerate() {
                    let DeValue::Table(table) = item.get_ref() else {
                        continue;
                    };
                    // An array-of-tables element spans its keys; take the last one starting before the offset.
                    let starts_before = item.span().start <= offset;
                    let next_starts_after =
                        items.get(i + 1).is_none_or(|n| n.span().start > offset);
                    if contains(item.span()) || (starts_before && next_starts_after) {
                        let name =
                            table
                                .iter()
                                .find(|(k, _)| k.get_ref() == "name")
                                .and_then(|(_, v)| match v.get_ref() {
                                    DeValue::String(s) => Some(format!("obstacle `{s}`")),
                                    _ => None,
                                });
                        return (
                            name.or_else(|| Some(format!("obstacle #{}", i + 1))),
                            inner_key(table),
                        );
                    }
                }
            }
            DeValue::Table(table) if contains(value.span()) || contains(key.span()) => {
                return (Some(format!("[{key_name}]")), inner_key(table));
            }
            _ if contains(value.span()) || contains(key.span()) => return (None, Some(key_name)),
            _ => {}
        }
    }
    (None, None)
}
