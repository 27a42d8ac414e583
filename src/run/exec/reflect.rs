//! `fix wall/reflect` in the executor: faces from the deck, the variable faces evaluated every
//! step between the engine's initial integration and the rest of the step (LAMMPS
//! post_integrate: after `nve/sphere` and `move/mesh` moved particles and meshes, so a variable
//! built on a mesh's reference point sees the plate where it is in this step).

use crate::deck::command::{BoundaryKind, ReflectFaceSpec, ReflectPosition, Statement};
use crate::deck::format::format_g;
use crate::deck::vars::VariableStyle;
use crate::deck::DeckError;
use crate::engine::{Fix, ReflectFace};

use super::{err, Executor, FixKind, State};

const FACE_NAMES: [[&str; 2]; 3] = [["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]];

/// The deck fix's faces for the engine: EDGE is the box face now, constants are scaled by the
/// length unit; variable faces start at 0 and are set at every step. Refused on periodic axes
/// (LAMMPS: "Cannot use fix wall/reflect in periodic dimension") and before the box exists.
pub(super) fn reflect_kind(
    st: &State,
    mask: u32,
    faces: &[ReflectFaceSpec],
    lattice_units: bool,
    (average, inelastic): (usize, bool),
) -> Result<FixKind, String> {
    let unit = st.length_unit(lattice_units);
    let bx = st
        .box_spec
        .ok_or("fix wall/reflect before the box exists (create_box or read_data first)")?;
    let mut out = Vec::with_capacity(faces.len());
    let mut variables = Vec::with_capacity(faces.len());
    for f in faces {
        let name = FACE_NAMES[f.axis][f.hi as usize];
        if st.boundary[f.axis][0] == BoundaryKind::Periodic {
            return Err(format!(
                "wall/reflect {name}: the {} boundary is periodic (a reflecting face needs a non-periodic boundary; LAMMPS: Cannot use fix wall/reflect in periodic dimension)",
                ["x", "y", "z"][f.axis]
            ));
        }
        let (position, variable) = match &f.position {
            ReflectPosition::Edge => (if f.hi { bx.hi[f.axis] } else { bx.lo[f.axis] }, None),
            ReflectPosition::Constant(x) => (x * unit, None),
            ReflectPosition::Variable(v) => (0.0, Some(v.clone())),
        };
        out.push(ReflectFace {
            axis: f.axis,
            hi: f.hi,
            position,
        });
        variables.push(variable);
    }
    Ok(FixKind::WallReflect {
        mask,
        faces: out,
        variables,
        unit,
        average,
        inelastic,
        handle: None,
    })
}

impl Executor<'_> {
    /// At the start of a run (LAMMPS init): every variable face names an equal-style variable.
    pub(super) fn check_reflect_variables(&self, s: &Statement) -> Result<(), DeckError> {
        for f in &self.st.fixes {
            let FixKind::WallReflect { variables, .. } = &f.kind else {
                continue;
            };
            for v in variables.iter().flatten() {
                match self.interp.variables().style(v) {
                    Some(VariableStyle::Equal) => {}
                    Some(other) => {
                        return Err(err(
                            s,
                            format!(
                                "fix wall/reflect {} ({}): v_{v} is a variable of style {}; a face needs an equal-style variable",
                                f.id,
                                f.origin,
                                other.keyword()
                            ),
                        ))
                    }
                    None => {
                        return Err(err(
                            s,
                            format!(
                                "fix wall/reflect {} ({}): no variable '{v}' (define it with 'variable {v} equal ...')",
                                f.id, f.origin
                            ),
                        ))
                    }
                }
            }
        }
        Ok(())
    }

    /// One engine step; variable `wall/reflect` faces are evaluated after the initial
    /// integration (the positions of this step) and set before the reflection.
    pub(super) fn advance(&mut self, s: &Statement) -> Result<(), DeckError> {
        let variable_faces = self.st.fixes.iter().any(|f| {
            matches!(&f.kind, FixKind::WallReflect { variables, .. } if variables.iter().any(Option::is_some))
        });
        let sim = self.st.sim.as_mut().expect("built");
        if !variable_faces {
            let r = sim.step().map_err(|e| err(s, e.to_string()));
            self.st.follow_reorder();
            return r;
        }
        sim.begin_step().map_err(|e| err(s, e.to_string()))?;
        let mut settings = Vec::new();
        for f in &self.st.fixes {
            let FixKind::WallReflect {
                variables,
                unit,
                handle: Some(h),
                ..
            } = &f.kind
            else {
                continue;
            };
            for (k, v) in variables.iter().enumerate() {
                let Some(v) = v else { continue };
                let x = self.interp.variables().evaluate(v, &self.st).map_err(|e| {
                    err(s, format!("fix wall/reflect {} ({}): {e}", f.id, f.origin))
                })?;
                if !x.is_finite() {
                    return Err(err(
                        s,
                        format!(
                            "fix wall/reflect {} ({}): v_{v} = {x} at step {}: a face position must be finite",
                            f.id,
                            f.origin,
                            self.st.step()
                        ),
                    ));
                }
                settings.push((*h, k, x * unit));
            }
        }
        let sim = self.st.sim.as_mut().expect("built");
        for (h, k, x) in settings {
            sim.set_reflect_position(h, k, x)
                .map_err(|e| err(s, e.to_string()))?;
        }
        let r = sim.finish_step().map_err(|e| err(s, e.to_string()));
        self.st.follow_reorder();
        r
    }

    /// After a run: reflections and their momentum per face so far (the load the faces carry,
    /// which the plate forces do not include), one line per fix.
    pub(super) fn reflect_summary(&mut self) {
        let Some(sim) = &self.st.sim else { return };
        let time = sim.time();
        let mut lines = Vec::new();
        for f in &self.st.fixes {
            let FixKind::WallReflect {
                handle: Some(h), ..
            } = &f.kind
            else {
                continue;
            };
            let Some(Fix::WallReflect(w)) = sim.fix(*h) else {
                continue;
            };
            let faces: Vec<String> = w
                .faces
                .iter()
                .enumerate()
                .map(|(k, face)| {
                    format!(
                        "{} {} reflections, impulse {} N s ({} N over {} s)",
                        FACE_NAMES[face.axis][face.hi as usize],
                        w.count[k],
                        format_g(w.impulse[k], 4),
                        format_g(if time > 0.0 { w.impulse[k] / time } else { 0.0 }, 4),
                        format_g(time, 4)
                    )
                })
                .collect();
            lines.push(format!("mcdem wall/reflect {}: {}", f.id, faces.join("; ")));
        }
        for l in lines {
            self.say(&l);
        }
    }
}
