//! Patching RON struct text: set fields of a plugin's config without knowing its type,
//! e.g. for parameter sweeps (`a: 2.5` on top of `(a: 3.0, b: 1.4)`) or to point a
//! reflex at another indicator (`indicator: "zmp"`).
//!
//! Works on the text, so numbers keep their exact spelling and enum variants their
//! names (a round trip through `ron::Value` would lose both).

/// Splits the top level of a RON struct `( key: value, ... )` (optionally with a
/// struct name before the parenthesis) into `(key, value text)` pairs. Comments are
/// dropped. Returns `None` if the text is not a parenthesised struct of named fields.
pub fn split_struct(text: &str) -> Option<(String, Vec<(String, String)>)> {
    let text = strip_comments(text);
    let t = text.trim();
    let open = t.find('(')?;
    let name = t[..open].trim().to_string();
    if !name.chars().all(|c| c.is_alphanumeric() || c == '_') || !t.ends_with(')') {
        return None;
    }
    let body = &t[open + 1..t.len() - 1];
    let mut fields = Vec::new();
    for item in split_top_level(body) {
        let item = item.trim();
        if item.is_empty() {
            continue;
        }
        let colon = find_top_level_colon(item)?;
        let key = item[..colon].trim();
        if key.is_empty() || !key.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return None;
        }
        fields.push((key.to_string(), item[colon + 1..].trim().to_string()));
    }
    Some((name, fields))
}

/// Sets `path` (dotted for nested structs, e.g. `profile.epsilon2`) to the RON text
/// `value` in the struct text `base`; an empty `base` stands for `()`. Nested
/// structs that are not written out are created.
///
/// # Errors
/// A message if `base` (or a nested value on the path) is not a struct of named
/// fields.
pub fn set_field(base: &str, path: &str, value: &str) -> Result<String, String> {
    let base = if base.trim().is_empty() { "()" } else { base };
    let (name, mut fields) = split_struct(base)
        .ok_or_else(|| format!("cannot set `{path}`: {base:?} is not a RON struct"))?;
    let (head, rest) = match path.split_once('.') {
        Some((h, r)) => (h, Some(r)),
        None => (path, None),
    };
    let pos = fields.iter().position(|(k, _)| k == head);
    let new_value = match rest {
        None => value.to_string(),
        Some(r) => {
            let inner = pos.map_or("()", |i| fields[i].1.as_str());
            set_field(inner, r, value)?
        }
    };
    match pos {
        Some(i) => fields[i].1 = new_value,
        None => fields.push((head.to_string(), new_value)),
    }
    let body: Vec<String> = fields.iter().map(|(k, v)| format!("{k}: {v}")).collect();
    Ok(format!("{name}({})", body.join(", ")))
}

fn strip_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let mut i = 0;
    let mut in_str = false;
    while i < b.len() {
        let c = b[i];
        if in_str {
            out.push(c as char);
            if c == b'\\' && i + 1 < b.len() {
                out.push(b[i + 1] as char);
                i += 2;
                continue;
            }
            if c == b'"' {
                in_str = false;
            }
            i += 1;
        } else if c == b'"' {
            in_str = true;
            out.push('"');
            i += 1;
        } else if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'/' && b.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
        } else {
            // Keep multi-byte characters intact.
            let ch = text[i..].chars().next().unwrap_or(' ');
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

fn split_top_level(body: &str) -> Vec<&str> {
    let mut parts = Vec::new();
    let mut depth = 0i32;
    let mut in_str = false;
    let mut escape = false;
    let mut start = 0;
    for (i, c) in body.char_indices() {
        if in_str {
            if escape {
                escape = false;
            } else if c == '\\' {
                escape = true;
            } else if c == '"' {
                in_str = false;
            }
            continue;
        }
        match c {
            '"' => in_str = true,
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&body[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&body[start..]);
    parts
}

fn find_top_level_colon(item: &str) -> Option<usize> {
    let mut depth = 0i32;
    let mut in_str = false;
    for (i, c) in item.char_indices() {
        if in_str {
            if c == '"' {
                in_str = false;
            }
            continue;
        }
        match c {
            '"' => in_str = true,
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            ':' if depth == 0 => return Some(i),
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_new_and_existing_fields() {
        assert_eq!(set_field("", "a", "2.5").as_deref(), Ok("(a: 2.5)"));
        assert_eq!(
            set_field("(a: 3.0, b: 1.4)", "a", "2.5").as_deref(),
            Ok("(a: 2.5, b: 1.4)")
        );
        assert_eq!(
            set_field("(b: [1, 2], s: \"x, y\")", "a", "1e-3").as_deref(),
            Ok("(b: [1, 2], s: \"x, y\", a: 1e-3)")
        );
    }

    #[test]
    fn sets_nested_fields_and_keeps_variants() {
        let base = "(crouch: Dynamic(signal: \"cp.x\", reference_distance: 0.03), // note\n profile: (epsilon2: 0.8))";
        let out = set_field(base, "profile.t_act1", "0.5").expect("patch");
        assert_eq!(
            out,
            "(crouch: Dynamic(signal: \"cp.x\", reference_distance: 0.03), profile: (epsilon2: 0.8, t_act1: 0.5))"
        );
        let out = set_field("()", "profile.t_act1", "0.5").expect("patch");
        assert_eq!(out, "(profile: (t_act1: 0.5))");
    }

    #[test]
    fn refuses_non_structs() {
        assert!(set_field("[1, 2]", "a", "1").is_err());
        assert!(set_field("(1, 2)", "a", "1").is_err());
    }
}
