//! From a deck's `fix property/global` values and model chains (`pair_style gran ...`,
//! `fix wall/gran ...`) to the engine's [`LawTable`], with LIGGGHTS' checks and the mcdem
//! plugin's model settings.

use std::collections::HashMap;

use crate::deck::command::{
    GranularModel, NormalModel, PropertyValue, RollingModel, TangentialModel,
};
use crate::engine::LawTable;
use crate::law::table::{Need, MATERIAL_PARAMS, PAIR_PARAMS, YOUNGS_MODULUS};
use crate::law::{
    AreaMode, CdtForce, CombineMode, EvalMode, Evaluation, Exponent, K2Mode, Material, Options,
    PairCoefficients, PairKind, PairLaw, PressureMode, ResetMode, Rolling, Tangential, VolumeMode,
    WallMode,
};

/// LIGGGHTS' Young's modulus limits without `soft_particles yes` / `hard_particles yes`, Pa.
pub const SOFT_LIMIT: f64 = 5e6;
/// See [`SOFT_LIMIT`].
pub const HARD_LIMIT: f64 = 1e9;

/// Model settings accepted by `model mcdem` (the plugin's list).
pub const MCDEM_SETTINGS: &[&str] = &[
    "overlap_exponent",
    "k2_mode",
    "reset",
    "mc_wall",
    "mc_area",
    "mc_combine",
    "mc_eval",
    "mc_tol",
    "mc_sweeps",
    "mc_relax",
    "mc_floor",
    "mc_volume",
    "pressure",
    "cdt_force",
    "tangential_damping",
    "limitForce",
    "clamp_pressure",
    "torsionTorque",
    "one_sided",
];
/// Model settings accepted by `model hertz`.
pub const HERTZ_SETTINGS: &[&str] = &["tangential_damping", "limitForce", "torsionTorque"];
/// Model settings accepted by `model hooke` (LIGGGHTS' `viscous`, `ktToKnUser` and the heating
/// and energy switches are not supported).
pub const HOOKE_SETTINGS: &[&str] = &["tangential_damping", "limitForce", "torsionTorque"];

/// The global properties defined so far, by name.
#[derive(Clone, Debug, Default)]
pub struct Properties {
    map: HashMap<String, PropertyValue>,
}

impl Properties {
    /// Define or replace a property.
    pub fn set(&mut self, name: &str, value: PropertyValue) {
        self.map.insert(name.to_string(), value);
    }

    /// Remove a property (its fix was unfixed).
    pub fn remove(&mut self, name: &str) {
        self.map.remove(name);
    }

    pub(crate) fn per_type(&self, name: &str, t: usize, ntypes: usize) -> Result<f64, String> {
        match self.map.get(name) {
            None => Err(format!(
                "missing 'fix ID all property/global {name} peratomtype ...' ({ntypes} values)"
            )),
            Some(PropertyValue::PerAtomType(v)) => {
                if v.len() < ntypes {
                    return Err(format!(
                        "property/global {name} has {} values but there are {ntypes} atom types",
                        v.len()
                    ));
                }
                Ok(v[t - 1])
            }
            Some(_) => Err(format!("property/global {name} must be 'peratomtype'")),
        }
    }

    fn scalar(&self, name: &str, who: &str) -> Result<f64, String> {
        match self.map.get(name) {
            None => Err(format!(
                "missing 'fix ID all property/global {name} scalar ...' (needed by {who})"
            )),
            Some(PropertyValue::Scalar(v)) => Ok(*v),
            Some(_) => Err(format!("property/global {name} must be 'scalar'")),
        }
    }

    /// `cohesionEnergyDensity` for every type pair (row-major, n×n), J/m³, for `cohesion sjkr`.
    pub(crate) fn cohesion_table(&self, ntypes: usize) -> Result<Vec<f64>, String> {
        let mut t = Vec::with_capacity(ntypes * ntypes);
        for a in 1..=ntypes {
            for b in 1..=ntypes {
                let k = self
                    .per_pair("cohesionEnergyDensity", a, b, ntypes)?
                    .ok_or("cohesion sjkr needs 'fix ID all property/global cohesionEnergyDensity peratomtypepair N ...'")?;
                t.push(k);
            }
        }
        Ok(t)
    }

    fn per_pair(
        &self,
        name: &str,
        a: usize,
        b: usize,
        ntypes: usize,
    ) -> Result<Option<f64>, String> {
        match self.map.get(name) {
            None => Ok(None),
            Some(PropertyValue::PerAtomTypePair { n, values }) => {
                if *n < ntypes {
                    return Err(format!(
                        "property/global {name} is given for {n} atom types but there are {ntypes}"
                    ));
                }
                let v = values[(a - 1) * n + (b - 1)];
                let w = values[(b - 1) * n + (a - 1)];
                if v != w {
                    return Err(format!(
                        "property/global {name}: the values for types {a}-{b} ({v}) and {b}-{a} ({w}) differ; the matrix must be symmetric"
                    ));
                }
                Ok(Some(v))
            }
            Some(_) => Err(format!(
                "property/global {name} must be 'peratomtypepair N'"
            )),
        }
    }

    fn required(
        &self,
        name: &str,
        a: usize,
        b: usize,
        ntypes: usize,
        why: &str,
    ) -> Result<f64, String> {
        self.per_pair(name, a, b, ntypes)?.ok_or_else(|| {
            format!(
                "missing 'fix ID all property/global {name} peratomtypepair {ntypes} ...' ({why})"
            )
        })
    }
}

/// The law options of a model chain (`wall` selects the settings that apply to walls).
pub fn options(model: &GranularModel) -> Result<Options, String> {
    let mut o = Options {
        tangential: match model.tangential {
            TangentialModel::History => Tangential::History,
            TangentialModel::NoHistory => Tangential::NoHistory,
            TangentialModel::Off => Tangential::Off,
        },
        rolling: match model.rolling {
            RollingModel::Cdt => Rolling::Cdt,
            RollingModel::Epsd2 => Rolling::Epsd2,
            RollingModel::Off => Rolling::Off,
        },
        ..Options::default()
    };
    let (name, allowed) = match model.normal {
        NormalModel::Mcdem => ("mcdem", MCDEM_SETTINGS),
        NormalModel::Hertz => ("hertz", HERTZ_SETTINGS),
        NormalModel::Hooke => ("hooke", HOOKE_SETTINGS),
    };
    if model.normal == NormalModel::Hooke {
        o.exponent = Exponent::Linear;
    }
    for (key, value) in &model.settings {
        if !allowed.contains(&key.as_str()) {
            return Err(format!(
                "'{key}' is not a setting of model {name} (supported: {})",
                allowed.join(" ")
            ));
        }
        let choice = |choices: &[&str]| -> Result<usize, String> {
            choices.iter().position(|c| c == value).ok_or_else(|| {
                format!(
                    "{key} '{value}': the value must be one of {}",
                    choices.join("|")
                )
            })
        };
        let on_off = || -> Result<bool, String> {
            match value.as_str() {
                "on" | "yes" => Ok(true),
                "off" | "no" => Ok(false),
                _ => Err(format!("{key} '{value}': the value must be on or off")),
            }
        };
        match key.as_str() {
            "overlap_exponent" => {
                o.exponent = match choice(&["1.5", "3/2", "1"])? {
                    2 => Exponent::Linear,
                    _ => Exponent::ThreeHalves,
                }
            }
            "k2_mode" => {
                o.k2_mode = [K2Mode::Growing, K2Mode::Constant][choice(&["growing", "constant"])?]
            }
            "reset" => {
                o.reset = [
                    ResetMode::Liggghts,
                    ResetMode::SelfConsistent,
                    ResetMode::LiggghtsLinearBug,
                ][choice(&["liggghts", "self_consistent", "liggghts_linear_bug"])?]
            }
            "mc_wall" => o.mc_wall = [WallMode::Off, WallMode::Mirror][choice(&["off", "mirror"])?],
            "mc_area" => o.mc_area = [AreaMode::Hertz, AreaMode::Lens][choice(&["hertz", "lens"])?],
            "mc_combine" => {
                o.mc_combine =
                    [CombineMode::Sum, CombineMode::Average][choice(&["sum", "average"])?]
            }
            "mc_volume" => {
                o.mc_volume = [VolumeMode::Sphere, VolumeMode::Lens, VolumeMode::Local]
                    [choice(&["sphere", "lens", "local"])?]
            }
            "pressure" => {
                o.pressure =
                    [PressureMode::Trace, PressureMode::Lateral][choice(&["trace", "lateral"])?]
            }
            "cdt_force" => {
                o.cdt_force = [CdtForce::ElasticActual, CdtForce::LiggghtsVirgin]
                    [choice(&["elastic_actual", "liggghts_virgin"])?]
            }
            "tangential_damping" => o.tangential_damping = on_off()?,
            "limitForce" => o.limit_force = on_off()?,
            "clamp_pressure" => o.clamp_pressure = on_off()?,
            // the time evaluation and its sweeps: [`evaluation`]
            "mc_eval" | "mc_tol" | "mc_sweeps" | "mc_relax" | "mc_floor" => {}
            // the wall's geometry, not the law: [`one_sided`]
            "one_sided" => {
                on_off()?;
            }
            _ => {
                // torsionTorque (shared with rolling_friction cdt)
                o.torsion_torque = on_off()?;
            }
        }
    }
    Ok(o)
}

/// Setting `one_sided on|off` of a mesh wall's model chain (default off): the contact of a
/// flat mesh is mirrored to its front side when a centre is behind it (docs/compaction.md
/// "One-sided plates"). Geometry of the wall, not part of the law: [`same_law`] ignores it.
pub fn one_sided(model: &GranularModel) -> Result<bool, String> {
    let mut on = false;
    for (key, value) in &model.settings {
        if key == "one_sided" {
            on = match value.as_str() {
                "on" | "yes" => true,
                "off" | "no" => false,
                _ => return Err(format!("one_sided '{value}': the value must be on or off")),
            };
        }
    }
    Ok(on)
}

/// The two chains give the same law: equal but for the wall-geometry setting `one_sided`.
pub fn same_law(a: &GranularModel, b: &GranularModel) -> bool {
    let strip = |m: &GranularModel| {
        let mut m = m.clone();
        m.settings.retain(|(k, _)| k != "one_sided");
        m
    };
    strip(a) == strip(b)
}

/// The time evaluation of the multi-contact term of a model chain (`mc_eval lagged|consistent`
/// and the sweep parameters `mc_tol`, `mc_sweeps`, `mc_relax`, `mc_floor`; docs/model.md §11.3),
/// checked against the chain's options.
pub fn evaluation(model: &GranularModel) -> Result<Evaluation, String> {
    let mut e = Evaluation::default();
    for (key, value) in &model.settings {
        let number = || -> Result<f64, String> {
            value
                .parse::<f64>()
                .map_err(|_| format!("{key} '{value}': the value must be a number"))
        };
        match key.as_str() {
            "mc_eval" => {
                e.mode = match value.as_str() {
                    "lagged" => EvalMode::Lagged,
                    "consistent" => EvalMode::Consistent,
                    _ => {
                        return Err(format!(
                            "mc_eval '{value}': the value must be one of lagged|consistent"
                        ))
                    }
                }
            }
            "mc_tol" => e.tolerance = number()?,
            "mc_sweeps" => {
                let v = number()?;
                if !(v >= 1.0 && v <= Evaluation::MAX_SWEEPS_LIMIT as f64 && v.fract() == 0.0) {
                    return Err(format!(
                        "mc_sweeps '{value}': the value must be an integer in 1..={}",
                        Evaluation::MAX_SWEEPS_LIMIT
                    ));
                }
                e.max_sweeps = v as u32;
            }
            "mc_relax" => e.relaxation = number()?,
            "mc_floor" => e.trace_floor = number()?,
            _ => {}
        }
    }
    e.validate(&options(model)?).map_err(|p| p.to_string())?;
    Ok(e)
}

/// The material of atom type `t` with LIGGGHTS' Young's modulus limits.
pub fn material(
    props: &Properties,
    t: usize,
    ntypes: usize,
    soft: bool,
    hard: bool,
) -> Result<Material, String> {
    let mut m = Material {
        youngs_modulus: 0.0,
        poissons_ratio: 0.0,
    };
    for p in &MATERIAL_PARAMS {
        (p.set)(&mut m, props.per_type(p.name, t, ntypes)?);
    }
    let (e, name) = ((YOUNGS_MODULUS.get)(&m), YOUNGS_MODULUS.name);
    if e < SOFT_LIMIT && !soft {
        return Err(format!(
            "{name} of atom type {t} = {e} Pa is below {SOFT_LIMIT} Pa, which LIGGGHTS refuses: add 'soft_particles yes' to the deck"
        ));
    }
    if e > HARD_LIMIT && !hard {
        return Err(format!(
            "{name} of atom type {t} = {e} Pa is above {HARD_LIMIT} Pa, which LIGGGHTS refuses: add 'hard_particles yes' to the deck"
        ));
    }
    m.validate().map_err(|e| format!("atom type {t}: {e}"))?;
    Ok(m)
}

/// Pair coefficients of types `a`, `b` as the model requires them: each coefficient of the
/// law's table ([`crate::law::table::PAIR_PARAMS`]) the model needs is required, the others
/// keep their defaults (`pullOffForce`, optional, is read by model mcdem).
pub fn coefficients(
    props: &Properties,
    model: &GranularModel,
    options: &Options,
    a: usize,
    b: usize,
    ntypes: usize,
) -> Result<PairCoefficients, String> {
    let mcdem = model.normal == NormalModel::Mcdem;
    let rolling = match model.rolling {
        RollingModel::Off => None,
        RollingModel::Cdt => Some("needed by rolling_friction cdt"),
        RollingModel::Epsd2 => Some("needed by rolling_friction epsd2"),
    };
    let mut c = PairCoefficients::hertz(0.0, 0.0);
    for p in &PAIR_PARAMS {
        let model_mcdem = format!("{}, model mcdem", p.symbol);
        let why = match p.need {
            Need::Always => Some("needed by every model"),
            Need::Friction if mcdem || model.tangential != TangentialModel::Off => {
                Some("needed by the tangential model")
            }
            Need::Rolling => rolling,
            Need::Mcdem if mcdem => Some(model_mcdem.as_str()),
            Need::LinearExponent if mcdem && options.exponent == Exponent::Linear => {
                Some("k1 in N/m, needed by overlap_exponent 1")
            }
            _ => None,
        };
        let value = match why {
            Some(why) => props.required(p.name, a, b, ntypes, why)?,
            None if mcdem && p.need == Need::Optional => props
                .per_pair(p.name, a, b, ntypes)?
                .unwrap_or(p.default.unwrap_or(0.0)),
            None => p.default.unwrap_or(0.0),
        };
        (p.set)(&mut c, value);
    }
    Ok(c)
}

/// One law, with the message naming the types.
#[allow(clippy::too_many_arguments)]
pub fn pair_law(
    props: &Properties,
    model: &GranularModel,
    a: usize,
    b: usize,
    ntypes: usize,
    soft: bool,
    hard: bool,
    kind: PairKind,
) -> Result<PairLaw, String> {
    let o = options(model)?;
    let ma = material(props, a, ntypes, soft, hard)?;
    let mb = material(props, b, ntypes, soft, hard)?;
    let c = coefficients(props, model, &o, a, b, ntypes)?;
    let ev = evaluation(model)?;
    let law = if model.normal == NormalModel::Hooke {
        let v = props.scalar("characteristicVelocity", "model hooke")?;
        PairLaw::hooke(&ma, &mb, &c, &o, kind, v)
    } else {
        PairLaw::new(&ma, &mb, &c, &o, kind)
    };
    law.and_then(|l| l.with_evaluation(ev))
        .map_err(|e| match kind {
            PairKind::Particle => format!("atom types {a} and {b}: {e}"),
            PairKind::Wall => format!("particle type {a} against wall type {b}: {e}"),
        })
}

/// The full law table: all particle pairs from `pair`, and for each wall type the wall laws from
/// its model chain (`walls`: wall type → chain).
pub fn law_table(
    props: &Properties,
    ntypes: usize,
    pair: &GranularModel,
    walls: &[(usize, GranularModel)],
    soft: bool,
    hard: bool,
) -> Result<LawTable, String> {
    let mut table = LawTable::new(ntypes);
    for t in 1..=ntypes {
        table
            .set_material(t as u32, material(props, t, ntypes, soft, hard)?)
            .map_err(|e| e.to_string())?;
    }
    for a in 1..=ntypes {
        for b in a..=ntypes {
            let law = pair_law(props, pair, a, b, ntypes, soft, hard, PairKind::Particle)?;
            table
                .set_pair(a as u32, b as u32, law)
                .map_err(|e| e.to_string())?;
        }
    }
    for (w, model) in walls {
        if *w == 0 || *w > ntypes {
            return Err(format!("the wall's atom type {w} is not in 1..{ntypes}"));
        }
        let (ew, ep) = (evaluation(model)?, evaluation(pair)?);
        let mirror = options(model)?.mc_wall == WallMode::Mirror;
        if mirror
            && model.normal == NormalModel::Mcdem
            && pair.normal == NormalModel::Mcdem
            && ew != ep
        {
            return Err(format!(
                "fix wall/gran model mcdem: the wall's multi-contact evaluation ({}) differs from the pair style's ({}): with 'mc_wall mirror' the sweeps solve for the wall contacts too, give both the same mc_eval and sweep settings",
                ew.describe(),
                ep.describe()
            ));
        }
        if options(model)?.mc_wall == WallMode::Mirror && pair.normal != NormalModel::Mcdem {
            return Err("fix wall/gran model mcdem: 'mc_wall mirror' needs the particle stress of a 'pair_style gran model mcdem'".into());
        }
        for a in 1..=ntypes {
            let law = pair_law(props, model, a, *w, ntypes, soft, hard, PairKind::Wall)?;
            table
                .set_wall(a as u32, *w as u32, law)
                .map_err(|e| e.to_string())?;
        }
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(normal: NormalModel, settings: &[(&str, &str)]) -> GranularModel {
        GranularModel {
            normal,
            tangential: TangentialModel::History,
            rolling: RollingModel::Off,
            cohesion_sjkr: false,
            settings: settings
                .iter()
                .map(|(a, b)| (a.to_string(), b.to_string()))
                .collect(),
        }
    }

    fn props(two: bool) -> Properties {
        let mut p = Properties::default();
        let n = if two { 2 } else { 1 };
        let pair = |v: f64| PropertyValue::PerAtomTypePair {
            n,
            values: vec![v; n * n],
        };
        p.set(
            "youngsModulus",
            PropertyValue::PerAtomType(vec![2.58e8, 7.62e10][..n].to_vec()),
        );
        p.set(
            "poissonsRatio",
            PropertyValue::PerAtomType(vec![0.3, 0.31][..n].to_vec()),
        );
        p.set("coefficientRestitution", pair(0.352));
        p.set("coefficientFriction", pair(0.561));
        p.set("UnloadingStiffness", pair(120.0));
        p.set("coefficientAdhesionStiffness", pair(0.5));
        p.set("coefficientPlasticityDepth", pair(0.99));
        p.set("multicontactPrefactor", pair(1.3));
        p
    }

    #[test]
    fn settings_map_to_options() {
        let o = options(&model(
            NormalModel::Mcdem,
            &[
                ("k2_mode", "constant"),
                ("limitForce", "on"),
                ("overlap_exponent", "1"),
            ],
        ))
        .unwrap();
        assert_eq!(o.k2_mode, K2Mode::Constant);
        assert!(o.limit_force);
        assert_eq!(o.exponent, Exponent::Linear);
        assert_eq!(o.tangential, Tangential::History);
        let e = options(&model(NormalModel::Hertz, &[("k2_mode", "constant")])).unwrap_err();
        assert!(
            e.contains("'k2_mode' is not a setting of model hertz"),
            "{e}"
        );
        let e = options(&model(NormalModel::Mcdem, &[("reset", "sometimes")])).unwrap_err();
        assert!(
            e.contains("liggghts|self_consistent|liggghts_linear_bug"),
            "{e}"
        );
    }

    #[test]
    fn builds_a_table_with_wall_laws() {
        let p = props(true);
        let t = law_table(
            &p,
            2,
            &model(NormalModel::Mcdem, &[]),
            &[(2, model(NormalModel::Mcdem, &[("mc_wall", "mirror")]))],
            false,
            true,
        )
        .unwrap();
        assert!(t.pair(1, 2).is_some() && t.pair(2, 2).is_some());
        assert_eq!(t.wall(1, 2).unwrap().options.mc_wall, WallMode::Mirror);
        assert_eq!(
            t.pair(1, 1).unwrap().coefficients.multicontact_prefactor,
            1.3
        );
    }

    #[test]
    fn liggghts_modulus_limits_and_missing_properties() {
        let p = props(true);
        let e = law_table(&p, 2, &model(NormalModel::Hertz, &[]), &[], false, false).unwrap_err();
        assert!(e.contains("add 'hard_particles yes'"), "{e}");
        let mut q = props(false);
        q.remove("coefficientFriction");
        let e = law_table(&q, 1, &model(NormalModel::Hertz, &[]), &[], false, false).unwrap_err();
        assert!(
            e.contains("missing 'fix ID all property/global coefficientFriction peratomtypepair 1"),
            "{e}"
        );
        let mut r = props(false);
        r.set("youngsModulus", PropertyValue::PerAtomType(vec![1e6]));
        let e = law_table(&r, 1, &model(NormalModel::Hertz, &[]), &[], false, false).unwrap_err();
        assert!(e.contains("soft_particles yes"), "{e}");
        let mut s = props(true);
        s.set(
            "coefficientRestitution",
            PropertyValue::PerAtomTypePair {
                n: 2,
                values: vec![0.3, 0.4, 0.5, 0.3],
            },
        );
        let e = law_table(&s, 2, &model(NormalModel::Hertz, &[]), &[], false, true).unwrap_err();
        assert!(e.contains("symmetric"), "{e}");
        let e = law_table(
            &props(false),
            2,
            &model(NormalModel::Hertz, &[]),
            &[],
            false,
            true,
        )
        .unwrap_err();
        assert!(e.contains("1 values but there are 2 atom types"), "{e}");
    }

    #[test]
    fn mirror_needs_a_mcdem_pair_style() {
        let e = law_table(
            &props(true),
            2,
            &model(NormalModel::Hertz, &[]),
            &[(2, model(NormalModel::Mcdem, &[("mc_wall", "mirror")]))],
            false,
            true,
        )
        .unwrap_err();
        assert!(e.contains("mc_wall mirror"), "{e}");
    }
}
