//! SAC's entropy temperature α: a learnable `log α` with target entropy `−dim(A)`, or a fixed
//! value.

use burn::module::{Module, Param};
use burn::tensor::{Device, Tensor, TensorData};
use serde::{Deserialize, Serialize};

/// How α is set: SB3's `ent_coef`.
///
/// In a configuration file: `"auto"` (learned, starting at 1), `"auto_0.1"` (learned, starting
/// at 0.1) or a number (fixed).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "EntCoefRepr", into = "EntCoefRepr")]
pub enum EntCoef {
    /// Learned by minimising `−log α · (log π + target entropy)` (Eq. 4.31), from `init`.
    Auto {
        /// Initial α (SB3: 1.0 for `"auto"`).
        init: f64,
    },
    /// Fixed α.
    Fixed(f64),
}

impl Default for EntCoef {
    /// `"auto"`: learned, starting at α = 1 (SB3 2.2.1 default).
    fn default() -> Self {
        EntCoef::Auto { init: 1.0 }
    }
}

/// The serialised form of [`EntCoef`].
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum EntCoefRepr {
    Text(String),
    Number(f64),
}

impl TryFrom<EntCoefRepr> for EntCoef {
    type Error = String;
    fn try_from(value: EntCoefRepr) -> Result<Self, Self::Error> {
        let coef = match value {
            EntCoefRepr::Number(x) => EntCoef::Fixed(x),
            EntCoefRepr::Text(s) if s == "auto" => EntCoef::Auto { init: 1.0 },
            EntCoefRepr::Text(s) => match s.strip_prefix("auto_").map(str::parse::<f64>) {
                Some(Ok(init)) => EntCoef::Auto { init },
                _ => {
                    return Err(format!(
                        "ent_coef: expected \"auto\", \"auto_<initial value>\" or a number, got \"{s}\""
                    ))
                }
            },
        };
        let value = match coef {
            EntCoef::Auto { init } => init,
            EntCoef::Fixed(x) => x,
        };
        if value.is_finite() && value > 0.0 {
            Ok(coef)
        } else {
            Err(format!(
                "ent_coef: α must be positive and finite, got {value}"
            ))
        }
    }
}

impl From<EntCoef> for EntCoefRepr {
    fn from(value: EntCoef) -> Self {
        match value {
            EntCoef::Auto { init } => {
                if init == 1.0 {
                    EntCoefRepr::Text("auto".into())
                } else {
                    EntCoefRepr::Text(format!("auto_{init}"))
                }
            }
            EntCoef::Fixed(x) => EntCoefRepr::Number(x),
        }
    }
}

/// The learnable `log α`, a module of its own with its own optimizer.
#[derive(Module, Debug)]
pub struct Temperature {
    /// `log α`, shape `[1]`.
    pub log_alpha: Param<Tensor<1>>,
}

impl Temperature {
    /// `log α = ln(init)`.
    pub fn new(init: f64, device: &Device) -> Self {
        Self {
            log_alpha: Param::from_data(TensorData::new(vec![init.ln() as f32], [1]), device),
        }
    }

    /// `log α` (tracked: gradients flow into it).
    pub fn log_alpha(&self) -> Tensor<1> {
        self.log_alpha.val()
    }

    /// `α = exp(log α)`, detached from the graph.
    pub fn alpha(&self) -> f32 {
        self.log_alpha.val().detach().exp().into_scalar::<f32>()
    }
}

/// The default target entropy, SB3's `"auto"`: `−dim(A)`.
pub fn auto_target_entropy(act_dim: usize) -> f64 {
    -(act_dim as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct Holder {
        ent_coef: EntCoef,
    }

    fn parse(text: &str) -> Result<EntCoef, toml::de::Error> {
        toml::from_str::<Holder>(text).map(|h| h.ent_coef)
    }

    #[test]
    fn reads_the_sb3_forms() {
        assert_eq!(
            parse("ent_coef = \"auto\"").unwrap(),
            EntCoef::Auto { init: 1.0 }
        );
        assert_eq!(
            parse("ent_coef = \"auto_0.1\"").unwrap(),
            EntCoef::Auto { init: 0.1 }
        );
        assert_eq!(parse("ent_coef = 0.2").unwrap(), EntCoef::Fixed(0.2));
        assert!(parse("ent_coef = \"automatic\"").is_err());
        assert!(parse("ent_coef = -1.0").is_err());
    }

    #[test]
    fn starts_at_the_initial_value() {
        let t = Temperature::new(0.25, &Device::flex());
        assert!((t.alpha() - 0.25).abs() < 1e-7);
        assert_eq!(auto_target_entropy(3), -3.0);
    }
}
