//! `write_data`: the atoms as they are now, in the data-file format both engines' `read_data`
//! take (src/deck/data.rs), so that a state made by one engine (a filled die) can be carried on
//! by the other.

use std::io::Write;
use std::path::PathBuf;

use crate::deck::command::{BoundaryKind, Statement};
use crate::deck::data::{write_data_text, DataAtom, DataFile};
use crate::deck::DeckError;
use crate::engine::Domain;
use crate::output::AtomicFile;

use super::{err, Executor};

impl Executor<'_> {
    /// `write_data FILE`: as LIGGGHTS, positions are first mapped into the box in the periodic
    /// dimensions (image flags counting the periods); the atoms are written in ID order.
    pub(super) fn write_data(&mut self, s: &Statement, file: &str) -> Result<(), DeckError> {
        let step = self.st.step();
        let path = PathBuf::from(match file.split_once('*') {
            Some((a, b)) => format!("{a}{step}{b}"),
            None => file.to_string(),
        });
        let data = self.data_file().map_err(|m| err(s, m))?;
        let title = format!(
            "LAMMPS data file via write_data, version mcdem {}, timestep = {step}",
            env!("CARGO_PKG_VERSION")
        );
        let text = write_data_text(&title, &data);
        let io = |e: std::io::Error| err(s, format!("cannot write {}: {e}", path.display()));
        let mut f = AtomicFile::create(&path).map_err(|e| err(s, e.to_string()))?;
        f.write_all(text.as_bytes()).map_err(io)?;
        f.commit().map_err(io)?;
        if !self.st.outputs.contains(&path) {
            self.st.outputs.push(path.clone());
        }
        let n = data.atoms.len();
        self.say(&format!("  {n} atoms written to {}", path.display()));
        Ok(())
    }

    pub(super) fn data_file(&self) -> Result<DataFile, String> {
        let b = self.st.box_spec.ok_or(
            "write_data before the simulation box is defined (create_box or read_data first)",
        )?;
        let domain = match &self.st.sim {
            Some(sim) => sim.domain().clone(),
            None => Domain {
                lo: b.lo,
                hi: b.hi,
                periodic: [0, 1, 2].map(|k| self.st.boundary[k][0] == BoundaryKind::Periodic),
            },
        };
        let p = self.st.parts();
        let mut order: Vec<usize> = (0..p.len()).collect();
        order.sort_by_key(|&i| p.id[i]);
        let atoms = order
            .into_iter()
            .map(|i| {
                let mut x = p.position[i];
                let mut image = p.image[i];
                domain.wrap(&mut x, &mut image);
                DataAtom {
                    id: p.id[i],
                    atom_type: p.atom_type[i] as usize,
                    diameter: 2.0 * p.radius[i],
                    density: self.st.density[i],
                    position: [x.x, x.y, x.z],
                    image,
                    velocity: p.velocity[i].into(),
                    omega: p.omega[i].into(),
                }
            })
            .collect();
        Ok(DataFile {
            atom_types: b.ntypes,
            box_lo: domain.lo.into(),
            box_hi: domain.hi.into(),
            atoms,
        })
    }
}
