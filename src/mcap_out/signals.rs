//! `/signals`: every column of `signals.csv`, one message per control tick, as
//! nested JSON objects that Foxglove's Plot panel reads by path.
//!
//! The mapping from a column name to its place in the message: a name without a
//! dot (`t`) is a field of the message; a name `<prefix>.<rest>` is field `<rest>`
//! of the object `<prefix>` (split at the first dot only), so `attitude.tau` is
//! plotted as `/signals.attitude.tau` and `truth.com_x` as `/signals.truth.com_x`.
//! A name already taken at its level (a plugin with id `t` beside the time) gets
//! `_` appended until it is free: `t.tau` is then `/signals.t_.tau`. Values: the
//! recorded f64s as JSON numbers (shortest round-trip form, so that they read back
//! bit for bit); NaN and ±∞, which JSON cannot hold, as `null` (signals.csv keeps
//! which one it was). `t` is the tick's time, s, always a number.

use serde_json::{Map, Value, json};
use upright_core::TimeSeries;

use super::json::number;

/// Where each column of a series goes in a `/signals` message.
#[derive(Clone, Debug, PartialEq)]
pub struct SignalPaths {
    /// Top-level fields in column order of their first column.
    fields: Vec<Field>,
}

#[derive(Clone, Debug, PartialEq)]
enum Field {
    /// A number: its key and column.
    Leaf(String, usize),
    /// An object: its key and its members (key, column).
    Group(String, Vec<(String, usize)>),
}

impl Field {
    fn key(&self) -> &str {
        match self {
            Self::Leaf(k, _) | Self::Group(k, _) => k,
        }
    }
}

/// `name`, with `_` appended while `taken` says it is taken.
fn free(name: &str, taken: impl Fn(&str) -> bool) -> String {
    let mut k = name.to_string();
    while taken(&k) {
        k.push('_');
    }
    k
}

impl SignalPaths {
    /// The mapping of a series' columns (module doc).
    pub fn new(columns: &[String]) -> Self {
        let mut fields: Vec<Field> = Vec::new();
        // Leaves first, so that a group never takes a plain column's name.
        for (c, name) in columns.iter().enumerate() {
            if !name.contains('.') {
                let k = free(name, |k| fields.iter().any(|f| f.key() == k));
                fields.push(Field::Leaf(k, c));
            }
        }
        let mut prefixes: Vec<(String, usize)> = Vec::new();
        for (c, name) in columns.iter().enumerate() {
            let Some((prefix, rest)) = name.split_once('.') else {
                continue;
            };
            let at = match prefixes.iter().find(|(p, _)| p == prefix) {
                Some(&(_, at)) => at,
                None => {
                    let k = free(prefix, |k| fields.iter().any(|f| f.key() == k));
                    fields.push(Field::Group(k, Vec::new()));
                    prefixes.push((prefix.to_string(), fields.len() - 1));
                    fields.len() - 1
                }
            };
            if let Field::Group(_, members) = &mut fields[at] {
                let k = free(rest, |k| members.iter().any(|(m, _)| m == k));
                members.push((k, c));
            }
        }
        Self { fields }
    }

    /// The message path of every column, in column order: `(column index, path)`,
    /// the path's parts joined by dots (`attitude.tau`; Foxglove's
    /// `/signals.attitude.tau`).
    pub fn paths(&self) -> Vec<(usize, String)> {
        let mut out = Vec::new();
        for f in &self.fields {
            match f {
                Field::Leaf(k, c) => out.push((*c, k.clone())),
                Field::Group(g, members) => {
                    out.extend(members.iter().map(|(k, c)| (*c, format!("{g}.{k}"))));
                }
            }
        }
        out.sort_by_key(|(c, _)| *c);
        out
    }

    /// One tick's message from its row of values (one per column).
    pub fn message(&self, row: &[f64]) -> Value {
        let value = |c: usize| number(row.get(c).copied().unwrap_or(f64::NAN));
        let mut m = Map::new();
        for f in &self.fields {
            match f {
                Field::Leaf(k, c) => {
                    m.insert(k.clone(), value(*c));
                }
                Field::Group(g, members) => {
                    let o: Map<String, Value> = members
                        .iter()
                        .map(|(k, c)| (k.clone(), value(*c)))
                        .collect();
                    m.insert(g.clone(), Value::Object(o));
                }
            }
        }
        Value::Object(m)
    }

    /// The JSON Schema of the messages (`upright.Signals`): every field required,
    /// each a number or `null`, except `t`, which is always a number.
    pub fn schema(&self, columns: &[String]) -> Value {
        let leaf = |c: usize| {
            let name = columns.get(c).map_or("", String::as_str);
            let ty = if name == "t" {
                json!("number")
            } else {
                json!(["number", "null"])
            };
            let what = if name == "t" {
                "time since the run's start, s".to_string()
            } else {
                format!("column `{name}` of signals.csv (null: NaN or infinite)")
            };
            json!({ "type": ty, "description": what })
        };
        let mut props = Map::new();
        let mut required = Vec::new();
        for f in &self.fields {
            required.push(json!(f.key()));
            let p = match f {
                Field::Leaf(_, c) => leaf(*c),
                Field::Group(g, members) => {
                    let inner: Map<String, Value> =
                        members.iter().map(|(k, c)| (k.clone(), leaf(*c))).collect();
                    let req: Vec<Value> = members.iter().map(|(k, _)| json!(k)).collect();
                    json!({
                        "type": "object",
                        "description": format!("the columns `{g}.*` of signals.csv"),
                        "properties": inner,
                        "required": req,
                    })
                }
            };
            props.insert(f.key().to_string(), p);
        }
        json!({
            "title": SCHEMA_NAME,
            "description": "Every signal of one control tick of an upright run, as in \
                signals.csv (docs/mcap_output.md)",
            "type": "object",
            "properties": props,
            "required": required,
        })
    }
}

/// Name of the `/signals` schema.
pub const SCHEMA_NAME: &str = "upright.Signals";

/// The messages of a series, one per row: `(t, message)`.
pub fn messages<'a>(
    series: &'a TimeSeries,
    paths: &'a SignalPaths,
) -> impl Iterator<Item = (f64, Value)> + 'a {
    let w = series.columns.len().max(1);
    series
        .values
        .chunks(w)
        .map(move |row| (row.first().copied().unwrap_or(0.0), paths.message(row)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cols(names: &[&str]) -> Vec<String> {
        names.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn columns_nest_by_their_first_dot() {
        let c = cols(&["t", "attitude.tau", "attitude.case", "truth.com_x", "x.a.b"]);
        let p = SignalPaths::new(&c);
        let m = p.message(&[0.5, 0.25, f64::NAN, -1.0, 2.0]);
        assert_eq!(
            m,
            json!({"t": 0.5, "attitude": {"tau": 0.25, "case": null},
                   "truth": {"com_x": -1.0}, "x": {"a.b": 2.0}})
        );
        let paths: Vec<String> = p.paths().into_iter().map(|(_, s)| s).collect();
        assert_eq!(
            paths,
            ["t", "attitude.tau", "attitude.case", "truth.com_x", "x.a.b"]
        );
    }

    #[test]
    fn a_taken_name_gets_an_underscore() {
        let c = cols(&["t", "t.tau", "t_"]);
        let p = SignalPaths::new(&c);
        assert_eq!(
            p.message(&[1.0, 2.0, 3.0]),
            json!({"t": 1.0, "t_": 3.0, "t__": {"tau": 2.0}})
        );
    }

    #[test]
    fn the_schema_requires_every_field_and_allows_null() {
        let c = cols(&["t", "a.x"]);
        let s = SignalPaths::new(&c).schema(&c);
        assert_eq!(s["title"], SCHEMA_NAME);
        assert_eq!(s["required"], json!(["t", "a"]));
        assert_eq!(s["properties"]["t"]["type"], "number");
        assert_eq!(
            s["properties"]["a"]["properties"]["x"]["type"],
            json!(["number", "null"])
        );
        assert_eq!(s["properties"]["a"]["required"], json!(["x"]));
    }
}
