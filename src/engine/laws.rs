//! The contact laws of a scene: one [`PairLaw`] per pair of atom types and one per particle
//! type × wall type, plus the per-type materials used by the time-step estimates.

use crate::law::{Material, PairKind, PairLaw};

use super::error::EngineError;

/// Laws by atom type (1-based, as in LIGGGHTS). Wall types are atom types too.
#[derive(Clone, Debug)]
pub struct LawTable {
    ntypes: usize,
    materials: Vec<Option<Material>>,
    pair: Vec<Option<PairLaw>>,
    wall: Vec<Option<PairLaw>>,
}

impl LawTable {
    /// An empty table for atom types `1..=ntypes`.
    pub fn new(ntypes: usize) -> LawTable {
        let n = ntypes + 1;
        LawTable {
            ntypes,
            materials: vec![None; n],
            pair: vec![None; n * n],
            wall: vec![None; n * n],
        }
    }

    /// Number of atom types.
    pub fn ntypes(&self) -> usize {
        self.ntypes
    }

    fn check_type(&self, t: u32, what: &str) -> Result<usize, EngineError> {
        let t = t as usize;
        if t == 0 || t > self.ntypes {
            Err(EngineError::Config(format!(
                "{what} type {t} is outside 1..={}",
                self.ntypes
            )))
        } else {
            Ok(t)
        }
    }

    /// Elastic properties of atom type `t` (used for the Rayleigh time step).
    pub fn set_material(&mut self, t: u32, material: Material) -> Result<(), EngineError> {
        let t = self.check_type(t, "atom")?;
        material
            .validate()
            .map_err(|e| EngineError::Config(format!("atom type {t}: {e}")))?;
        self.materials[t] = Some(material);
        Ok(())
    }

    /// Material of atom type `t`, if set.
    pub fn material(&self, t: u32) -> Option<&Material> {
        self.materials.get(t as usize).and_then(|m| m.as_ref())
    }

    /// The particle–particle law for types `a` and `b` (stored for both orders).
    pub fn set_pair(&mut self, a: u32, b: u32, law: PairLaw) -> Result<(), EngineError> {
        let a = self.check_type(a, "atom")?;
        let b = self.check_type(b, "atom")?;
        if law.kind != PairKind::Particle {
            return Err(EngineError::Config(format!(
                "the law for atom types {a} and {b} must be a particle law (PairKind::Particle)"
            )));
        }
        let n = self.ntypes + 1;
        self.pair[a * n + b] = Some(law.clone());
        self.pair[b * n + a] = Some(law);
        Ok(())
    }

    /// The particle–wall law for particle type `particle_type` against a wall of type `wall_type`.
    pub fn set_wall(
        &mut self,
        particle_type: u32,
        wall_type: u32,
        law: PairLaw,
    ) -> Result<(), EngineError> {
        let a = self.check_type(particle_type, "particle")?;
        let b = self.check_type(wall_type, "wall")?;
        if law.kind != PairKind::Wall {
            return Err(EngineError::Config(format!(
                "the law for particle type {a} against wall type {b} must be a wall law (PairKind::Wall)"
            )));
        }
        self.wall[a * (self.ntypes + 1) + b] = Some(law);
        Ok(())
    }

    /// The particle–particle law for types `a`, `b`.
    #[inline(always)]
    pub fn pair(&self, a: u32, b: u32) -> Option<&PairLaw> {
        self.pair
            .get(a as usize * (self.ntypes + 1) + b as usize)
            .and_then(|l| l.as_ref())
    }

    /// The particle–wall law for particle type `a` against wall type `w`.
    #[inline(always)]
    pub fn wall(&self, a: u32, w: u32) -> Option<&PairLaw> {
        self.wall
            .get(a as usize * (self.ntypes + 1) + w as usize)
            .and_then(|l| l.as_ref())
    }

    /// One line per distinct law among the particle types for which `used` is true: the type
    /// pairs it serves (particle pairs `a-b`, particle on wall `a/w`), its main coefficients
    /// and every option, so that a run's output names its laws.
    pub fn describe(&self, used: impl Fn(u32) -> bool) -> Vec<String> {
        let n = self.ntypes as u32;
        let mut groups: Vec<(&PairLaw, Vec<String>)> = Vec::new();
        let pairs = (1..=n).flat_map(|a| (a..=n).map(move |b| (a, b)));
        let pairs = pairs.filter(|&(a, b)| used(a) && used(b));
        let walls = (1..=n).flat_map(|a| (1..=n).map(move |w| (a, w)));
        let walls = walls.filter(|&(a, _)| used(a));
        let entries = pairs
            .filter_map(|(a, b)| self.pair(a, b).map(|l| (l, format!("{a}-{b}"))))
            .chain(walls.filter_map(|(a, w)| self.wall(a, w).map(|l| (l, format!("{a}/{w}")))));
        for (law, label) in entries {
            match groups.iter_mut().find(|(l, _)| *l == law) {
                Some((_, labels)) => labels.push(label),
                None => groups.push((law, vec![label])),
            }
        }
        groups
            .into_iter()
            .map(|(law, labels)| {
                format!(
                    "{} {}: {}",
                    if law.kind == PairKind::Wall {
                        "particle/wall types"
                    } else {
                        "particle types"
                    },
                    labels.join(" "),
                    law.describe()
                )
            })
            .collect()
    }

    /// All particle–particle laws that are set.
    pub fn pair_laws(&self) -> impl Iterator<Item = &PairLaw> {
        self.pair.iter().flatten()
    }

    /// All particle–wall laws that are set.
    pub fn wall_laws(&self) -> impl Iterator<Item = &PairLaw> {
        self.wall.iter().flatten()
    }
}
