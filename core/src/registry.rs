//! The plugin registry, collected with `inventory` from every linked crate.
//!
//! A plugin registers once:
//!
//! ```ignore
//! inventory::submit!(upright_core::PluginRegistration::of::<MyIndicatorFactory>());
//! ```
//!
//! where `MyIndicatorFactory` implements [`PluginFactory`]. Plugins in another crate
//! are only collected if that crate is linked into the binary: reference it (e.g.
//! `use upright_plugins as _;`).

use std::fmt;
use std::path::Path;
use std::sync::OnceLock;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::config::{ConfigError, ConfigSource, Validate, parse_config, to_ron};
use crate::error::RegistryError;
use crate::plugin::{InstabilityIndicator, Reflex, Sensor};
use crate::robot::Robot;

/// The four kinds of plugin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PluginKind {
    /// A [`Robot`]: simulated or replayed.
    Robot,
    /// A [`Sensor`].
    Sensor,
    /// An [`InstabilityIndicator`].
    Indicator,
    /// A [`Reflex`].
    Reflex,
}

impl PluginKind {
    /// All kinds in listing order.
    pub const ALL: [PluginKind; 4] = [Self::Robot, Self::Sensor, Self::Indicator, Self::Reflex];

    /// Lower-case name, as used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::Robot => "robot",
            Self::Sensor => "sensor",
            Self::Indicator => "indicator",
            Self::Reflex => "reflex",
        }
    }
}

impl fmt::Display for PluginKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a plugin is built with besides its own config.
#[derive(Clone, Copy, Debug)]
pub struct BuildContext<'a> {
    /// The scenario's seed (robots seed their noise from it).
    pub seed: u64,
    /// Control period, s.
    pub control_dt: f64,
    /// Physics step, s (for simulated robots).
    pub physics_dt: f64,
    /// Directory that relative paths in configs are resolved against.
    pub base_dir: &'a Path,
}

/// A built plugin instance.
pub enum Built {
    /// A robot.
    Robot(Box<dyn Robot>),
    /// A sensor.
    Sensor(Box<dyn Sensor>),
    /// An indicator.
    Indicator(Box<dyn InstabilityIndicator>),
    /// A reflex.
    Reflex(Box<dyn Reflex>),
}

impl Built {
    /// The kind of the instance.
    pub fn kind(&self) -> PluginKind {
        match self {
            Self::Robot(_) => PluginKind::Robot,
            Self::Sensor(_) => PluginKind::Sensor,
            Self::Indicator(_) => PluginKind::Indicator,
            Self::Reflex(_) => PluginKind::Reflex,
        }
    }
}

/// Types a factory can build; ties the output type to its [`PluginKind`].
pub trait PluginOutput {
    /// The kind of plugin this type is.
    const KIND: PluginKind;
    /// Wraps it.
    fn into_built(self) -> Built;
}

impl PluginOutput for Box<dyn Robot> {
    const KIND: PluginKind = PluginKind::Robot;
    fn into_built(self) -> Built {
        Built::Robot(self)
    }
}
impl PluginOutput for Box<dyn Sensor> {
    const KIND: PluginKind = PluginKind::Sensor;
    fn into_built(self) -> Built {
        Built::Sensor(self)
    }
}
impl PluginOutput for Box<dyn InstabilityIndicator> {
    const KIND: PluginKind = PluginKind::Indicator;
    fn into_built(self) -> Built {
        Built::Indicator(self)
    }
}
impl PluginOutput for Box<dyn Reflex> {
    const KIND: PluginKind = PluginKind::Reflex;
    fn into_built(self) -> Built {
        Built::Reflex(self)
    }
}

/// A plugin type: its name, description, typed config and constructor.
pub trait PluginFactory: 'static {
    /// Name used as `type` in scenarios; unique across all kinds.
    const NAME: &'static str;
    /// One line for `upright list`.
    const DESCRIPTION: &'static str;
    /// True for an oracle: an indicator that reads ground truth (default false).
    const ORACLE: bool = false;
    /// The typed config (`#[serde(deny_unknown_fields, default)]`; its `Default` is
    /// the documented default).
    type Config: DeserializeOwned + Serialize + Default + Validate;
    /// What is built: `Box<dyn Robot>`, `Box<dyn Sensor>`,
    /// `Box<dyn InstabilityIndicator>` or `Box<dyn Reflex>`.
    type Output: PluginOutput;

    /// Builds an instance from a validated config.
    ///
    /// # Errors
    /// If the config refers to something that cannot be used (unreadable file...).
    fn build(config: Self::Config, ctx: &BuildContext<'_>) -> Result<Self::Output, ConfigError>;
}

/// One registered plugin, as collected by `inventory`.
pub struct PluginRegistration {
    /// Name used as `type` in scenarios.
    pub name: &'static str,
    /// Kind of plugin.
    pub kind: PluginKind,
    /// One-line description.
    pub description: &'static str,
    /// Reads ground truth: for comparison only.
    pub oracle: bool,
    /// Rust type of the factory (for duplicate reports).
    pub origin: fn() -> &'static str,
    /// Parses the config and builds an instance.
    pub build: fn(&ConfigSource, &BuildContext<'_>) -> Result<Built, ConfigError>,
    /// The default config, as RON text.
    pub default_config: fn() -> String,
}

impl PluginRegistration {
    /// The registration of factory `F`.
    pub const fn of<F: PluginFactory>() -> Self {
        Self {
            name: F::NAME,
            kind: <F::Output as PluginOutput>::KIND,
            description: F::DESCRIPTION,
            oracle: F::ORACLE,
            origin: std::any::type_name::<F>,
            build: build_erased::<F>,
            default_config: default_config_of::<F>,
        }
    }
}

fn build_erased<F: PluginFactory>(
    src: &ConfigSource,
    ctx: &BuildContext<'_>,
) -> Result<Built, ConfigError> {
    let cfg: F::Config = parse_config(src)?;
    Ok(F::build(cfg, ctx)?.into_built())
}

fn default_config_of<F: PluginFactory>() -> String {
    to_ron(&F::Config::default())
}

inventory::collect!(PluginRegistration);

/// All registered plugins, sorted by kind and name.
pub struct Registry {
    entries: Vec<&'static PluginRegistration>,
}

impl Registry {
    /// The registry of every plugin linked into this binary, built once.
    ///
    /// # Errors
    /// [`RegistryError::Duplicate`] if two plugins share a name.
    pub fn global() -> Result<&'static Registry, RegistryError> {
        static REGISTRY: OnceLock<Result<Registry, RegistryError>> = OnceLock::new();
        REGISTRY
            .get_or_init(|| {
                Registry::from_entries(inventory::iter::<PluginRegistration>().collect())
            })
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Builds a registry from explicit entries (sorted here).
    ///
    /// # Errors
    /// [`RegistryError::Duplicate`] naming both registrations of a name.
    pub fn from_entries(
        mut entries: Vec<&'static PluginRegistration>,
    ) -> Result<Self, RegistryError> {
        entries.sort_by(|a, b| a.name.cmp(b.name).then((a.origin)().cmp((b.origin)())));
        for w in entries.windows(2) {
            if w[0].name == w[1].name {
                return Err(RegistryError::Duplicate {
                    name: w[0].name.to_string(),
                    first: format!("{} ({})", (w[0].origin)(), w[0].kind),
                    second: format!("{} ({})", (w[1].origin)(), w[1].kind),
                });
            }
        }
        entries.sort_by_key(|e| (e.kind, e.name));
        Ok(Self { entries })
    }

    /// Every registration, sorted by kind then name.
    pub fn entries(&self) -> &[&'static PluginRegistration] {
        &self.entries
    }

    /// Sorted names of the plugins of one kind.
    pub fn names(&self, kind: PluginKind) -> Vec<String> {
        self.entries
            .iter()
            .filter(|e| e.kind == kind)
            .map(|e| e.name.to_string())
            .collect()
    }

    /// Finds the plugin of `kind` named `name`.
    ///
    /// # Errors
    /// [`RegistryError::Unknown`] with the sorted list of known names of that kind.
    pub fn find(
        &self,
        kind: PluginKind,
        name: &str,
    ) -> Result<&'static PluginRegistration, RegistryError> {
        self.entries
            .iter()
            .find(|e| e.kind == kind && e.name == name)
            .copied()
            .ok_or_else(|| RegistryError::Unknown {
                kind: kind.name().to_string(),
                name: name.to_string(),
                known: self.names(kind),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::Observation;

    #[derive(Clone)]
    struct Zero;
    impl InstabilityIndicator for Zero {
        fn update(&mut self, _obs: &Observation, _out: &mut [f64]) -> f64 {
            0.0
        }
    }
    #[derive(Default, Serialize, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct NoConfig {}
    impl Validate for NoConfig {}

    struct A;
    impl PluginFactory for A {
        const NAME: &'static str = "zero";
        const DESCRIPTION: &'static str = "always stable";
        type Config = NoConfig;
        type Output = Box<dyn InstabilityIndicator>;
        fn build(_: NoConfig, _: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
            Ok(Box::new(Zero))
        }
    }
    struct B;
    impl PluginFactory for B {
        const NAME: &'static str = "zero";
        const DESCRIPTION: &'static str = "another zero";
        type Config = NoConfig;
        type Output = Box<dyn InstabilityIndicator>;
        fn build(_: NoConfig, _: &BuildContext<'_>) -> Result<Self::Output, ConfigError> {
            Ok(Box::new(Zero))
        }
    }
    static REG_A: PluginRegistration = PluginRegistration::of::<A>();
    static REG_B: PluginRegistration = PluginRegistration::of::<B>();

    #[test]
    fn duplicate_names_are_reported_with_both_origins() {
        let e = Registry::from_entries(vec![&REG_A, &REG_B])
            .err()
            .expect("duplicate");
        let msg = e.to_string();
        assert!(msg.contains("`zero`"), "{msg}");
        assert!(msg.contains("::A") && msg.contains("::B"), "{msg}");
    }

    #[test]
    fn unknown_name_lists_known_sorted() {
        let r = Registry::from_entries(vec![&REG_A]).expect("registry");
        let e = r
            .find(PluginKind::Indicator, "zeroo")
            .err()
            .expect("unknown");
        assert_eq!(
            e,
            RegistryError::Unknown {
                kind: "indicator".into(),
                name: "zeroo".into(),
                known: vec!["zero".into()]
            }
        );
        assert!(r.find(PluginKind::Reflex, "zero").is_err());
        assert!(r.find(PluginKind::Indicator, "zero").is_ok());
    }
}
