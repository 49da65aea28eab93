//! Plugin configuration: typed configs parsed from RON text, with their checks.

use serde::Serialize;
use serde::de::DeserializeOwned;
use thiserror::Error;

use crate::error::{FieldError, Location};

/// Range and consistency checks of a typed configuration, run after parsing.
pub trait Validate {
    /// Checks every field.
    ///
    /// # Errors
    /// The first field whose value is not acceptable.
    fn validate(&self) -> Result<(), FieldError> {
        Ok(())
    }
}

/// The RON text of one plugin's `config`, as written in a scenario.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConfigSource {
    /// The text, e.g. `(a: 3.0, b: 1.4)`; empty when the scenario gives no config.
    pub text: String,
    /// Where the text starts in its file (1-based), for error positions.
    pub origin: Location,
}

impl ConfigSource {
    /// A config source not taken from a file (origin 1:1).
    pub fn inline(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            origin: Location { line: 1, col: 1 },
        }
    }

    /// Converts a location inside `text` to a location in the file.
    pub fn absolute(&self, inner: Location) -> Location {
        if inner.line <= 1 {
            Location {
                line: self.origin.line,
                col: self.origin.col + inner.col.saturating_sub(1),
            }
        } else {
            Location {
                line: self.origin.line + inner.line - 1,
                col: inner.col,
            }
        }
    }

    /// Location of a field's name in the text (the last segment of a dotted path),
    /// or the start of the config if the field is not written out (a default).
    pub fn locate_field(&self, field: &str) -> Location {
        let key = field.rsplit('.').next().unwrap_or(field);
        let key = key.split('[').next().unwrap_or(key);
        let bytes = self.text.as_bytes();
        let mut from = 0;
        while let Some(pos) = self.text[from..].find(key) {
            let start = from + pos;
            let end = start + key.len();
            let before_ok = start == 0
                || !(bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_');
            let after = self.text[end..].trim_start();
            if before_ok && after.starts_with(':') {
                return self.absolute(location_of_offset(&self.text, start));
            }
            from = end;
        }
        self.origin
    }
}

/// 1-based line and column of a byte offset in `text`.
pub fn location_of_offset(text: &str, offset: usize) -> Location {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Location { line, col }
}

/// Errors of one plugin config.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ConfigError {
    /// The text is not valid RON for this config type (syntax error, unknown or
    /// missing field, wrong type). The location is inside the config text.
    #[error("{message}")]
    Parse {
        /// Where, relative to the config text.
        location: Location,
        /// RON's message (names the field and what was expected).
        message: String,
    },
    /// A field has a value outside its range.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// Something else about the config is wrong (e.g. a model file cannot be read).
    #[error("{0}")]
    Other(String),
}

/// RON options used for every file upright reads: `Some(..)` may be omitted, and a
/// newtype variant holding a struct may be written `Push(at: 1.0, ...)`.
pub fn ron_options() -> ron::Options {
    use ron::extensions::Extensions;
    ron::Options::default()
        .with_default_extension(Extensions::IMPLICIT_SOME)
        .with_default_extension(Extensions::UNWRAP_VARIANT_NEWTYPES)
}

/// The message of a RON parse error `e` in `text`, with a hint where RON's own
/// message does not say what to write. With the extensions of [`ron_options`], an
/// optional struct spelled `Some((field: …))` fails with "Expected identifier"
/// (`Some` is read as a newtype variant whose struct is written without its own
/// parentheses); the hint names the two spellings that work.
pub fn ron_error_message(text: &str, e: &ron::error::SpannedError) -> String {
    let message = e.code.to_string();
    if !matches!(e.code, ron::Error::ExpectedIdentifier) {
        return message;
    }
    let Some(at) = byte_offset(text, e.span.start.line, e.span.start.col) else {
        return message;
    };
    let before = text[..at].trim_end();
    let inner_struct = text[at..].trim_start().starts_with('(');
    let after_some = before
        .strip_suffix('(')
        .is_some_and(|b| b.trim_end().ends_with("Some"));
    if inner_struct && after_some {
        format!(
            "{message}: an optional struct is written without `Some`, `(field: …)`, or \
             as `Some(field: …)`, not `Some((field: …))`"
        )
    } else {
        message
    }
}

/// Byte offset in `text` of the 1-based `line` and `col` (in characters).
fn byte_offset(text: &str, line: usize, col: usize) -> Option<usize> {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.checked_sub(1)?)
        .map(str::len)
        .sum();
    let rest = text.get(start..)?;
    let within = rest
        .char_indices()
        .nth(col.checked_sub(1)?)
        .map_or(rest.len(), |(i, _)| i);
    Some(start + within)
}

/// Parses a typed config from `src`: an empty text gives `C::default()`. The result
/// is validated.
///
/// # Errors
/// [`ConfigError::Parse`] for malformed text, [`ConfigError::Field`] for a value out of
/// range.
pub fn parse_config<C>(src: &ConfigSource) -> Result<C, ConfigError>
where
    C: DeserializeOwned + Default + Validate,
{
    let cfg: C = if src.text.trim().is_empty() {
        C::default()
    } else {
        ron_options()
            .from_str(&src.text)
            .map_err(|e| ConfigError::Parse {
                location: Location {
                    line: e.span.start.line,
                    col: e.span.start.col,
                },
                message: ron_error_message(&src.text, &e),
            })?
    };
    cfg.validate()?;
    Ok(cfg)
}

/// Pretty RON text of a config, for `upright list --configs` and documentation.
pub fn to_ron<C: Serialize>(cfg: &C) -> String {
    ron::ser::to_string_pretty(cfg, ron::ser::PrettyConfig::default().struct_names(false))
        .unwrap_or_else(|e| format!("<cannot print config: {e}>"))
}

/// Checks helpers for [`Validate`] implementations.
pub mod check {
    use crate::error::FieldError;

    /// The first item whose `key` repeats an earlier item's, as `(its index, the
    /// earlier one's)`; `None` if every key is unique. For lists whose items are
    /// looked up by a key (names, factor levels): the caller words the error.
    pub fn first_repeat<'a, T, K: PartialEq>(
        items: &'a [T],
        key: impl Fn(&'a T) -> K,
    ) -> Option<(usize, usize)> {
        items.iter().enumerate().find_map(|(i, x)| {
            let k = key(x);
            items[..i].iter().position(|y| key(y) == k).map(|j| (i, j))
        })
    }

    /// `value` must be finite and > 0.
    ///
    /// # Errors
    /// A [`FieldError`] naming `field`.
    pub fn positive(field: &str, value: f64) -> Result<(), FieldError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(FieldError::new(field, value, "must be a finite number > 0"))
        }
    }

    /// `value` must be finite and ≥ 0.
    ///
    /// # Errors
    /// A [`FieldError`] naming `field`.
    pub fn non_negative(field: &str, value: f64) -> Result<(), FieldError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(FieldError::new(field, value, "must be a finite number ≥ 0"))
        }
    }

    /// `value` must lie in `[lo, hi]`.
    ///
    /// # Errors
    /// A [`FieldError`] naming `field`.
    pub fn in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), FieldError> {
        if value.is_finite() && (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(FieldError::new(
                field,
                value,
                format!("must lie in [{lo}, {hi}]"),
            ))
        }
    }

    /// `value` must lie in the open interval `(lo, hi)`.
    ///
    /// # Errors
    /// A [`FieldError`] naming `field`.
    pub fn in_open_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), FieldError> {
        if value.is_finite() && value > lo && value < hi {
            Ok(())
        } else {
            Err(FieldError::new(
                field,
                value,
                format!("must lie in ({lo}, {hi})"),
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An optional struct spelled `Some((…))` gets a hint naming the spellings that
    /// work, located where RON stops; other errors keep RON's message; both
    /// spellings the hint names parse.
    #[test]
    fn some_of_a_struct_gets_a_hint() {
        #[derive(Debug, Default, serde::Deserialize)]
        #[serde(deny_unknown_fields, default)]
        struct Inner {
            gain: [f64; 2],
        }
        #[derive(Debug, Default, serde::Deserialize)]
        #[serde(deny_unknown_fields, default)]
        struct Outer {
            x: f64,
            inner: Option<Inner>,
        }
        let parse = |t: &str| ron_options().from_str::<Outer>(t);
        let text = "(x: 1.0,\n inner: Some( (gain: (0.0, 1.0))))";
        let e = parse(text).expect_err("Some((…)) is refused");
        let m = ron_error_message(text, &e);
        assert!(m.starts_with("Expected identifier: "), "{m}");
        assert!(m.contains("`Some(field: …)`"), "{m}");
        for ok in [
            "(inner: (gain: (0.0, 1.0)))",
            "(inner: Some(gain: (0.0, 1.0)))",
        ] {
            let o = parse(ok).expect(ok);
            assert_eq!(o.inner.map(|i| i.gain), Some([0.0, 1.0]), "{ok}");
        }
        let text = "(x: 1.0, y: 2.0)";
        let e = parse(text).expect_err("unknown field");
        assert_eq!(ron_error_message(text, &e), e.code.to_string());
        let text = "(x: 1.0, inner: Some(1.0))";
        let e = parse(text).expect_err("not a struct");
        assert!(!ron_error_message(text, &e).contains("optional struct"));
    }

    #[test]
    fn first_repeat_finds_the_first_key_given_twice() {
        assert_eq!(check::first_repeat(&[1, 2, 3], |x| *x), None);
        assert_eq!(check::first_repeat(&[1, 2, 1, 2], |x| *x), Some((2, 0)));
        assert_eq!(
            check::first_repeat(&["a", "B", "b"], |x| x.to_lowercase()),
            Some((2, 1))
        );
        assert_eq!(check::first_repeat(&[0u8; 0], |x| *x), None);
    }

    #[test]
    fn byte_offsets_of_lines_and_columns() {
        let t = "ab\nçd\nef";
        assert_eq!(byte_offset(t, 1, 1), Some(0));
        assert_eq!(byte_offset(t, 2, 2), Some(5));
        assert_eq!(byte_offset(t, 3, 3), Some(t.len()));
        assert_eq!(byte_offset(t, 0, 1), None);
    }

    #[derive(Debug, Default, PartialEq, serde::Deserialize)]
    #[serde(deny_unknown_fields, default)]
    struct Cfg {
        a: f64,
        b: f64,
    }
    impl Validate for Cfg {
        fn validate(&self) -> Result<(), FieldError> {
            check::non_negative("b", self.b)
        }
    }

    #[test]
    fn empty_text_gives_default() {
        let c: Cfg = parse_config(&ConfigSource::inline("")).expect("default");
        assert_eq!(c, Cfg::default());
    }

    #[test]
    fn unknown_field_names_the_field_and_place() {
        let src = ConfigSource {
            text: "(\n  a: 1.0,\n  bogus: 2.0,\n)".into(),
            origin: Location { line: 10, col: 20 },
        };
        match parse_config::<Cfg>(&src) {
            Err(ConfigError::Parse { location, message }) => {
                assert!(message.contains("bogus"), "{message}");
                assert_eq!(src.absolute(location).line, 12);
            }
            other => panic!("expected parse error, got {other:?}"),
        }
    }

    #[test]
    fn out_of_range_is_a_field_error_located_in_the_file() {
        let src = ConfigSource {
            text: "(a: 1.0, b: -2.0)".into(),
            origin: Location { line: 5, col: 17 },
        };
        let e = parse_config::<Cfg>(&src).expect_err("must be an error");
        match e {
            ConfigError::Field(f) => {
                assert_eq!(f.field, "b");
                assert_eq!(f.value, "-2.0");
                assert_eq!(src.locate_field("b"), Location { line: 5, col: 26 });
            }
            other => panic!("expected field error, got {other:?}"),
        }
    }

    #[test]
    fn locate_field_ignores_substrings() {
        let src = ConfigSource::inline("(ab: 1, b: 2)");
        assert_eq!(src.locate_field("b").col, 9);
    }
}
