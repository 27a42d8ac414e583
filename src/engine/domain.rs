//! The simulation box: bounds, periodicity, minimum image and wrapping (LAMMPS `Domain`).

use nalgebra::Vector3;

use super::error::EngineError;

/// An axis-aligned box, periodic or fixed per dimension (LAMMPS `boundary p p f` is
/// `periodic = [true, true, false]`). In a fixed dimension a particle centre that leaves
/// `[lo, hi]` stops the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// Lower corner, m.
    pub lo: Vector3<f64>,
    /// Upper corner, m.
    pub hi: Vector3<f64>,
    /// Periodic per dimension x, y, z.
    pub periodic: [bool; 3],
}

impl Domain {
    /// A box from `lo` to `hi` (m), checked to have positive, finite extents.
    pub fn new(
        lo: Vector3<f64>,
        hi: Vector3<f64>,
        periodic: [bool; 3],
    ) -> Result<Domain, EngineError> {
        for k in 0..3 {
            if !(lo[k].is_finite() && hi[k].is_finite() && hi[k] > lo[k]) {
                return Err(EngineError::Config(format!(
                    "box bounds in dimension {k} must be finite with lo < hi (got {} .. {})",
                    lo[k], hi[k]
                )));
            }
        }
        Ok(Domain { lo, hi, periodic })
    }

    /// The closed box from −`half` to `half` (m) in each dimension, for tests.
    #[cfg(test)]
    pub(crate) fn closed_cube(half: f64) -> Domain {
        Domain::new(
            Vector3::from([-half; 3]),
            Vector3::from([half; 3]),
            [false; 3],
        )
        .unwrap()
    }

    /// Edge lengths hi − lo, m.
    pub fn length(&self) -> Vector3<f64> {
        self.hi - self.lo
    }

    /// Box volume, m³.
    pub fn volume(&self) -> f64 {
        let l = self.length();
        l.x * l.y * l.z
    }

    /// The minimum-image form of the periodic dimensions, for the force loops.
    pub fn periodicity(&self) -> Periodicity {
        let l = self.length();
        Periodicity {
            periodic: self.periodic,
            length: [l.x, l.y, l.z],
            half: [0.5 * l.x, 0.5 * l.y, 0.5 * l.z],
        }
    }

    /// Map a position into the box in the periodic dimensions (LAMMPS `Domain::pbc`); `image`
    /// counts the periods crossed (LAMMPS image flags: +1 for each wrap from the high side).
    pub fn wrap(&self, x: &mut Vector3<f64>, image: &mut [i32; 3]) {
        for k in 0..3 {
            if self.periodic[k] {
                let l = self.hi[k] - self.lo[k];
                let before = x[k];
                if x[k] < self.lo[k] {
                    x[k] += l;
                    if x[k] < self.lo[k] {
                        x[k] = self.lo[k] + (x[k] - self.lo[k]).rem_euclid(l);
                    }
                }
                if x[k] >= self.hi[k] {
                    x[k] -= l;
                    if x[k] >= self.hi[k] {
                        x[k] = self.lo[k] + (x[k] - self.lo[k]).rem_euclid(l);
                    }
                }
                x[k] = x[k].max(self.lo[k]);
                if x[k] != before {
                    image[k] += ((before - x[k]) / l).round() as i32;
                }
            }
        }
    }

    /// Shift `x` by whole periods so that it is within half a box of `near` in the periodic
    /// dimensions (LAMMPS `Domain::remap_near`, used by `fix move`).
    pub fn remap_near(&self, x: &mut Vector3<f64>, near: &Vector3<f64>) {
        for k in 0..3 {
            if self.periodic[k] {
                let l = self.hi[k] - self.lo[k];
                let shift = ((x[k] - near[k]) / l).round();
                if shift != 0.0 {
                    x[k] -= shift * l;
                }
            }
        }
    }

    /// The first fixed dimension in which `x` is outside `[lo, hi]`, if any.
    pub fn outside(&self, x: &Vector3<f64>) -> Option<usize> {
        (0..3).find(|&k| {
            let inside = x[k] >= self.lo[k] && x[k] <= self.hi[k];
            !self.periodic[k] && !inside
        })
    }
}

/// Periodic lengths in the form the force loops use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Periodicity {
    /// Periodic per dimension.
    pub periodic: [bool; 3],
    /// Box lengths, m.
    pub length: [f64; 3],
    /// Half the box lengths, m.
    pub half: [f64; 3],
}

impl Periodicity {
    /// Replace a separation vector by its minimum image (LAMMPS `Domain::minimum_image`).
    #[inline(always)]
    pub fn minimum_image(&self, d: &mut Vector3<f64>) {
        for k in 0..3 {
            if self.periodic[k] && d[k].abs() > self.half[k] {
                if d[k] < 0.0 {
                    d[k] += self.length[k];
                } else {
                    d[k] -= self.length[k];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Domain {
        Domain::new(
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 2.0, 3.0),
            [true, true, false],
        )
        .unwrap()
    }

    #[test]
    fn minimum_image_and_wrap() {
        let d = unit_box();
        let p = d.periodicity();
        let mut v = Vector3::new(0.9, -1.5, 2.9);
        p.minimum_image(&mut v);
        assert!((v.x + 0.1).abs() < 1e-15 && (v.y - 0.5).abs() < 1e-15);
        assert_eq!(v.z, 2.9, "z is not periodic");
        let mut x = Vector3::new(1.25, -0.5, 1.0);
        let mut image = [0; 3];
        d.wrap(&mut x, &mut image);
        assert!((x.x - 0.25).abs() < 1e-15 && (x.y - 1.5).abs() < 1e-15);
        assert_eq!(image, [1, -1, 0]);
        let mut far = Vector3::new(-7.5, 4.5, 1.0);
        d.wrap(&mut far, &mut image);
        assert!((far.x - 0.5).abs() < 1e-12 && (far.y - 0.5).abs() < 1e-12);
        assert_eq!(image, [-7, 1, 0], "several periods at once");
        let mut y = Vector3::new(3.1, 0.5, 0.5);
        d.remap_near(&mut y, &Vector3::new(0.05, 0.5, 0.5));
        assert!((y.x - 0.1).abs() < 1e-12);
        assert_eq!(d.outside(&Vector3::new(0.5, 0.5, 3.5)), Some(2));
        assert_eq!(d.outside(&Vector3::new(-5.0, 9.0, 1.0)), None);
        assert!(Domain::new(Vector3::zeros(), Vector3::zeros(), [false; 3]).is_err());
    }
}
