//! Named signals: the scalar channels plugins publish each tick, recorded as a time
//! series and readable by later plugins.

use crate::error::PluginError;

/// Index of a signal in [`crate::Observation::signals`], resolved once at init.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SignalId(pub usize);

/// The names of all signals of a pipeline, in storage order. Names are
/// `"<plugin id>.<signal>"`, e.g. `"attitude.tau"` or `"fusion.roll"`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SignalLayout {
    names: Vec<String>,
}

impl SignalLayout {
    /// Appends the signals of one plugin and returns the index range they occupy.
    pub fn push_plugin(&mut self, plugin_id: &str, local: &[String]) -> std::ops::Range<usize> {
        let start = self.names.len();
        self.names
            .extend(local.iter().map(|n| format!("{plugin_id}.{n}")));
        start..self.names.len()
    }

    /// All signal names in storage order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of signals.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True if there are no signals.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Looks a signal up by full name.
    ///
    /// # Errors
    /// A [`PluginError`] for `requester` that lists the available names.
    pub fn resolve(&self, requester: &str, name: &str) -> Result<SignalId, PluginError> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(SignalId)
            .ok_or_else(|| {
                PluginError::new(
                    requester,
                    format!(
                        "no signal named `{name}`; available signals: {}",
                        self.names.join(", ")
                    ),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_prefixes_and_resolves() {
        let mut l = SignalLayout::default();
        let r = l.push_plugin("a", &["x".into(), "y".into()]);
        assert_eq!(r, 0..2);
        let r = l.push_plugin("b", &["x".into()]);
        assert_eq!(r, 2..3);
        assert_eq!(l.resolve("me", "b.x").map(|s| s.0), Ok(2));
        let e = l.resolve("me", "c.x").expect_err("must be an error");
        assert!(e.message.contains("a.x, a.y, b.x"), "{e}");
    }
}
