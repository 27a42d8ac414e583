//! From a deck's `fix property/global` values and model chains (`pair_style gran ...`,
//! `fix wall/gran ...`) to the engine's [`LawTable`], with LIGGGHTS' checks and the mcdem
//! plugin's model settings.

use std::collections::HashMap;

use crate::deck::command::{
    GranularModel, NormalModel, PropertyValue, RollingModel, TangentialModel,
};
use crate::engine::LawTable;
use crate::law::table::{
    setting, settings_of, Need, Value, CHARACTERISTIC_VELOCITY, MATERIAL_PARAMS, MODEL_HERTZ,
    MODEL_HOOKE, MODEL_MCDEM, ONE_SIDED, PAIR_PARAMS, ROLLING, TANGENTIAL, YOUNGS_MODULUS,
};
use crate::law::{
    Evaluation, Exponent, Material, Options, PairCoefficients, PairKind, PairLaw, Rolling,
    Tangential, WallMode,
};

/// LIGGGHTS' Young's modulus limits without `soft_particles yes` / `hard_particles yes`, Pa.
pub const SOFT_LIMIT: f64 = 5e6;
/// See [`SOFT_LIMIT`].
pub const HARD_LIMIT: f64 = 1e9;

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

/// The law options of a model chain: its tangential and rolling models and its settings, each
/// looked up in the law's table ([`crate::law::table::SETTINGS`]), which says the models that
/// accept it and the values it takes.
pub fn options(model: &GranularModel) -> Result<Options, String> {
    let mut o = Options::default();
    let chain = [
        (TANGENTIAL, tangential_name(model.tangential)),
        (ROLLING, rolling_name(model.rolling)),
    ];
    for (row, value) in chain {
        row.apply(&mut o, value).map_err(|e| e.to_string())?;
    }
    let (name, bit) = model_name(model.normal);
    if model.normal == NormalModel::Hooke {
        o.exponent = Exponent::Linear;
    }
    for (key, value) in &model.settings {
        let row = settings_of(bit).find(|s| s.name == key).ok_or_else(|| {
            let names: Vec<&str> = settings_of(bit).map(|s| s.name).collect();
            format!(
                "'{key}' is not a setting of model {name} (supported: {})",
                names.join(" ")
            )
        })?;
        row.apply(&mut o, value).map_err(|e| e.to_string())?;
    }
    Ok(o)
}

/// The deck's name and the table's bit of a normal model.
fn model_name(normal: NormalModel) -> (&'static str, u8) {
    match normal {
        NormalModel::Mcdem => ("mcdem", MODEL_MCDEM),
        NormalModel::Hertz => ("hertz", MODEL_HERTZ),
        NormalModel::Hooke => ("hooke", MODEL_HOOKE),
    }
}

/// The table's value of the chain's tangential model (the deck's words are the table's: the
/// parser's enum carries the choice).
fn tangential_name(t: TangentialModel) -> &'static str {
    TANGENTIAL.name_of(match t {
        TangentialModel::History => Tangential::History,
        TangentialModel::NoHistory => Tangential::NoHistory,
        TangentialModel::Off => Tangential::Off,
    } as u8)
}

/// The table's value of the chain's rolling model.
fn rolling_name(r: RollingModel) -> &'static str {
    ROLLING.name_of(match r {
        RollingModel::Cdt => Rolling::Cdt,
        RollingModel::Epsd2 => Rolling::Epsd2,
        RollingModel::Off => Rolling::Off,
    } as u8)
}

/// Setting `one_sided on|off` of a mesh wall's model chain (default off): the contact of a
/// flat mesh is mirrored to its front side when a centre is behind it (docs/compaction.md
/// "One-sided plates"). Geometry of the wall, not part of the law: [`same_law`] ignores it.
pub fn one_sided(model: &GranularModel) -> Result<bool, String> {
    let mut on = ONE_SIDED.parse(ONE_SIDED.default);
    for (key, value) in &model.settings {
        if key == ONE_SIDED.name {
            on = ONE_SIDED.parse(value);
        }
    }
    Ok(on.map_err(|e| e.to_string())? == Value::Code(1))
}

/// The two chains give the same law: equal but for the wall-geometry setting `one_sided`.
pub fn same_law(a: &GranularModel, b: &GranularModel) -> bool {
    let strip = |m: &GranularModel| {
        let mut m = m.clone();
        m.settings.retain(|(k, _)| k != ONE_SIDED.name);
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
        if let Some(row) = setting(key) {
            row.apply_evaluation(&mut e, value)
                .map_err(|e| e.to_string())?;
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
            "{name} of atom type {t} = {e:e} Pa is below {SOFT_LIMIT:e} Pa, which LIGGGHTS refuses: add 'soft_particles yes' to the deck"
        ));
    }
    if e > HARD_LIMIT && !hard {
        return Err(format!(
            "{name} of atom type {t} = {e:e} Pa is above {HARD_LIMIT:e} Pa, which LIGGGHTS refuses: add 'hard_particles yes' to the deck"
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
        let v = props.scalar(CHARACTERISTIC_VELOCITY.name, "model hooke")?;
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
    use crate::law::K2Mode;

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
        // Numbers in exponent form (before: 1e308 written with 308 digits).
        assert!(
            e.contains("of atom type 2 = 7.62e10 Pa is above 1e9 Pa"),
            "{e}"
        );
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
