//! Material files (TOML): the particle material, its particle–particle pair coefficients and the
//! `[wall]` (plate) material, with the keys LIGGGHTS uses for its global properties.
//!
//! ```toml
//! name = "MCC-A"
//! youngsModulus = 2.58e8          # Pa
//! poissonsRatio = 0.30
//! density = 1541.1                # kg/m³
//! coefficientRestitution = 0.352
//! coefficientFriction = 0.561
//! coefficientRollingFriction = 0.3
//! UnloadingStiffness = 120        # k2/k1
//! coefficientAdhesionStiffness = 0.5   # kc/k1
//! coefficientPlasticityDepth = 0.99    # φ_f
//! pullOffForce = 0.0              # N
//! multicontactPrefactor = 1.3     # β
//! [wall]
//! youngsModulus = 7.62e10
//! poissonsRatio = 0.31
//! coefficientRestitution = 0.352
//! coefficientFriction = 0.707
//! coefficientRollingFriction = 0.01
//! ```
//! Wall keys not given (the hysteretic ratios, β) default to the particle's.

use std::path::Path;

use serde::Deserialize;

use crate::law::table::{Need, Param, MATERIAL_PARAMS, PAIR_PARAMS};
use crate::law::{Exponent, Material, PairCoefficients, ParamError};

/// Particle size distribution of the volume distribution Q3 (paper Table 1), m.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SizeDistribution {
    /// x10, m: 10 % of the particle volume is in smaller particles.
    pub x10: f64,
    /// x50, m: the volume median.
    pub x50: f64,
    /// x90, m: 90 % of the particle volume is in smaller particles.
    pub x90: f64,
}

/// A number at `key` of `t` (TOML integers too), None if absent.
fn number(t: &toml::Table, key: &str, at: &str) -> Result<Option<f64>, MaterialError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Float(v)) => Ok(Some(*v)),
        Some(toml::Value::Integer(v)) => Ok(Some(*v as f64)),
        Some(v) => Err(MaterialError(format!("{at}{key} = {v}: expected a number"))),
    }
}

/// Refuse a key of `t` that is neither a parameter of the table (`pair`: which of the pair
/// coefficients this section takes) nor one of `extra`.
fn known_keys(
    t: &toml::Table,
    at: &str,
    extra: &[&str],
    pair: impl Fn(&Param<PairCoefficients>) -> bool,
) -> Result<(), MaterialError> {
    let names = || {
        MATERIAL_PARAMS
            .iter()
            .map(|p| p.name)
            .chain(PAIR_PARAMS.iter().filter(|p| pair(p)).map(|p| p.name))
            .chain(extra.iter().copied())
    };
    match t.keys().find(|k| !names().any(|n| n == k.as_str())) {
        Some(k) => Err(MaterialError(format!(
            "{at}unknown key '{k}' (expected one of {})",
            names().collect::<Vec<_>>().join(", ")
        ))),
        None => Ok(()),
    }
}

/// A parameter's value in `t`, else `fallback`, else the error naming it as required.
fn value<T>(
    t: &toml::Table,
    p: &Param<T>,
    fallback: Option<f64>,
    at: &str,
) -> Result<f64, MaterialError> {
    number(t, p.name, at)?.or(fallback).ok_or_else(|| {
        MaterialError(format!(
            "{at}missing key '{}' ({}, {})",
            p.name, p.description, p.unit
        ))
    })
}

/// The material of section `t` (both parameters required).
fn material(t: &toml::Table, at: &str) -> Result<Material, MaterialError> {
    let mut m = Material {
        youngs_modulus: 0.0,
        poissons_ratio: 0.0,
    };
    for p in &MATERIAL_PARAMS {
        (p.set)(&mut m, value(t, p, None, at)?);
    }
    Ok(m)
}

/// A particle material with its particle–particle and particle–wall coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialSet {
    /// The material's name (`name`; default: the file's path as given).
    pub name: String,
    /// The particle's elasticity (`youngsModulus` E, Pa; `poissonsRatio` ν).
    pub particle: Material,
    /// kg/m³.
    pub density: f64,
    /// Particle–particle coefficients (the top-level keys).
    pub pair: PairCoefficients,
    /// The plate's elasticity (`[wall] youngsModulus`, Pa; `poissonsRatio`).
    pub wall: Material,
    /// Particle–wall coefficients (`[wall]`; keys not given there are the particle's).
    pub wall_pair: PairCoefficients,
    /// The size distribution (`[psd] x10`, `x50`, `x90`, m), if the file gives one.
    pub psd: Option<SizeDistribution>,
}

/// A material file that could not be read or is invalid.
#[derive(Debug)]
pub struct MaterialError(pub String);

impl std::fmt::Display for MaterialError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MaterialError {}

impl MaterialSet {
    /// Parse a material file's text; `origin` names it in messages. The keys are the law's
    /// parameter names ([`crate::law::table`]), with their defaults; `[wall]` takes the same
    /// pair coefficients but `LoadingStiffness`, and keys it does not give are the particle's.
    pub fn parse(text: &str, origin: &str, exponent: Exponent) -> Result<Self, MaterialError> {
        let top: toml::Table =
            toml::from_str(text).map_err(|e| MaterialError(format!("{origin}: {e}")))?;
        let at = format!("{origin}: ");
        known_keys(&top, &at, &["name", "density", "psd", "wall"], |_| true)?;
        let wall_at = format!("{origin}: [wall] ");
        let w = match top.get("wall") {
            Some(toml::Value::Table(w)) => w,
            Some(_) => return Err(MaterialError(format!("{at}'wall' must be a table"))),
            None => return Err(MaterialError(format!("{at}missing table [wall]"))),
        };
        known_keys(w, &wall_at, &[], |p| p.need != Need::LinearExponent)?;
        let mut pair = PairCoefficients::hertz(0.0, 0.0);
        for p in &PAIR_PARAMS {
            (p.set)(&mut pair, value(&top, p, p.default, &at)?);
        }
        let mut wall_pair = pair;
        for p in &PAIR_PARAMS {
            (p.set)(&mut wall_pair, value(w, p, Some((p.get)(&pair)), &wall_at)?);
        }
        let name = match top.get("name") {
            None => origin.to_string(),
            Some(toml::Value::String(n)) => n.clone(),
            Some(v) => return Err(MaterialError(format!("{at}name = {v}: expected a string"))),
        };
        let density = number(&top, "density", &at)?
            .ok_or_else(|| MaterialError(format!("{at}missing key 'density' (kg/m^3)")))?;
        let psd = match top.get("psd") {
            None => None,
            Some(v) => Some(
                v.clone()
                    .try_into::<SizeDistribution>()
                    .map_err(|e| MaterialError(format!("{at}[psd]: {e}")))?,
            ),
        };
        let set = MaterialSet {
            name,
            particle: material(&top, &at)?,
            density,
            pair,
            wall: material(w, &wall_at)?,
            wall_pair,
            psd,
        };
        let at = |section: &str, e: ParamError| MaterialError(format!("{origin}: {section}{e}"));
        set.particle.validate().map_err(|e| at("", e))?;
        set.pair.validate(exponent).map_err(|e| at("", e))?;
        set.wall.validate().map_err(|e| at("[wall] ", e))?;
        set.wall_pair
            .validate(exponent)
            .map_err(|e| at("[wall] ", e))?;
        if !(set.density.is_finite() && set.density > 0.0) {
            return Err(MaterialError(format!(
                "{origin}: parameter density = {} is out of range: allowed > 0 kg/m^3",
                set.density
            )));
        }
        Ok(set)
    }

    /// Read and parse a material file.
    pub fn load(path: &Path, exponent: Exponent) -> Result<Self, MaterialError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            MaterialError(format!("cannot read material file {}: {e}", path.display()))
        })?;
        Self::parse(&text, &path.display().to_string(), exponent)
    }
}
