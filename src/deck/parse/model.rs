//! The granular model chain (`model ... tangential ... rolling_friction ...`), `pair_style`,
//! `pair_coeff`.

use super::*;

pub(super) const CHAIN: &[&str] = &[
    "model",
    "tangential",
    "cohesion",
    "rolling_friction",
    "surface",
];

/// Parse `model ... [tangential ...] [cohesion off] [rolling_friction ...] [surface default]`
/// in LIGGGHTS' fixed order, starting at the cursor.
pub(super) fn model_chain(a: &mut Args) -> Result<GranularModel, String> {
    let mut m = GranularModel {
        normal: NormalModel::Hertz,
        tangential: TangentialModel::Off,
        rolling: RollingModel::Off,
        cohesion_sjkr: false,
        settings: Vec::new(),
    };
    if a.peek() != Some("model") {
        return Err(match a.peek() {
            Some(w) if CHAIN.contains(&w) => format!(
                "'{w}' before 'model': the model keywords go in the order {} (LIGGGHTS: wrong keyword order)",
                CHAIN.join(", ")
            ),
            Some(w) => format!("expected 'model hertz|hooke|mcdem', got '{w}'"),
            None => "missing 'model hertz|hooke|mcdem'".into(),
        });
    }
    let mut stage = 0;
    while let Some(kw) = a.peek() {
        let Some(k) = CHAIN.iter().position(|c| *c == kw) else {
            break;
        };
        if k < stage {
            return Err(format!(
                "'{kw}' is out of order: the model keywords go in the order {} (LIGGGHTS: wrong keyword order)",
                CHAIN.join(", ")
            ));
        }
        stage = k + 1;
        a.i += 1;
        match kw {
            "model" => {
                m.normal = match a.keyword("normal model", NORMAL_MODELS)? {
                    "hertz" => NormalModel::Hertz,
                    "hooke" => NormalModel::Hooke,
                    _ => NormalModel::Mcdem,
                }
            }
            "tangential" => {
                m.tangential = match a.keyword("tangential model", TANGENTIAL_MODELS)? {
                    "history" => TangentialModel::History,
                    "no_history" => TangentialModel::NoHistory,
                    _ => TangentialModel::Off,
                }
            }
            "cohesion" => {
                m.cohesion_sjkr = a.keyword("cohesion model", COHESION_MODELS)? == "sjkr";
            }
            "rolling_friction" => {
                m.rolling = match a.keyword("rolling_friction model", ROLLING_MODELS)? {
                    "cdt" => RollingModel::Cdt,
                    "epsd2" => RollingModel::Epsd2,
                    _ => RollingModel::Off,
                }
            }
            _ => {
                a.keyword("surface model", &["default"])?;
            }
        }
    }
    if m.rolling == RollingModel::Epsd2 && m.tangential != TangentialModel::History {
        // LIGGGHTS keeps the EPSD2 torque in the tangential model's history and asserts it.
        return Err("rolling_friction epsd2 needs 'tangential history' (LIGGGHTS: epsd2 keeps its torque in the contact history of the tangential model)".into());
    }
    Ok(m)
}

/// Model settings `key value ...` up to the end.
pub(super) fn model_settings(
    a: &mut Args,
    m: &mut GranularModel,
    place: &str,
) -> Result<(), String> {
    while let Some(key) = a.peek() {
        if CHAIN.contains(&key) {
            return Err(format!(
                "'{key}' after {place}: the model keywords ({}) come first (LIGGGHTS: Unknown argument or wrong keyword order)",
                CHAIN.join(", ")
            ));
        }
        a.i += 1;
        let value = a
            .word(&format!("the value of model setting '{key}'"))?
            .to_string();
        m.settings.push((key.to_string(), value));
    }
    Ok(())
}

pub(super) fn pair_style(a: &mut Args) -> Result<Command, String> {
    match a.word("the pair style (gran or mcdem)")? {
        "gran" => {
            let mut m = model_chain(a)?;
            model_settings(a, &mut m, "the model settings")?;
            Ok(Command::PairStyle(m))
        }
        "mcdem" => {
            // The launcher's short form: `model mcdem` implied, `tangential history` unless named.
            if a.peek() == Some("model") {
                return Err("pair_style mcdem: 'model mcdem' is implied; drop the 'model' keyword (or write pair_style gran model mcdem ...)".into());
            }
            let mut words: Vec<String> = vec!["model".into(), "mcdem".into()];
            if a.peek() != Some("tangential") {
                words.push("tangential".into());
                words.push("history".into());
            }
            words.extend(a.w[a.i..].iter().cloned());
            a.i = a.w.len();
            let mut b = Args { w: &words, i: 0 };
            let mut m = model_chain(&mut b)?;
            model_settings(&mut b, &mut m, "the model settings")?;
            Ok(Command::PairStyle(m))
        }
        w => Err(unknown("pair style", w, &["gran", "mcdem"])),
    }
}

pub(super) fn pair_coeff(a: &mut Args) -> Result<Command, String> {
    let i = a.word("the first type (*)")?;
    let j = a.word("the second type (*)")?;
    if i != "*" || j != "*" {
        return Err(format!(
            "pair_coeff {i} {j}: granular pair styles take their coefficients from fix property/global; write 'pair_coeff * *'"
        ));
    }
    Ok(Command::PairCoeff)
}

#[cfg(test)]
#[path = "model_tests.rs"]
mod tests;
