//! Probes: the mass-weighted mean velocity of a fixed set of nodes, as a VISAR sees
//! the free surface it points at. The set is chosen once (Lagrangian), so the probe
//! follows the material it started on.

use crate::state::ParticleState;
use crate::tensor::Vector;

/// Which velocity a probe reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProbeComponent {
    /// One Cartesian component (0 = x).
    Axis(usize),
    /// Radial velocity about the origin, v·x/|x| (in the x-y plane).
    Radial,
}

/// A probe over the nodes that start inside a box.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    pub name: String,
    pub component: ProbeComponent,
    /// Indices of the member nodes in the state.
    pub members: Vec<usize>,
}

impl Probe {
    /// The nodes of `state` inside [min, max] (inclusive).
    pub fn select<const D: usize>(
        name: &str,
        component: ProbeComponent,
        state: &ParticleState<D>,
        min: &Vector<D>,
        max: &Vector<D>,
    ) -> Probe {
        let members = (0..state.len())
            .filter(|&i| {
                (0..D).all(|k| state.position[i][k] >= min[k] && state.position[i][k] <= max[k])
            })
            .collect();
        Probe {
            name: name.to_string(),
            component,
            members,
        }
    }

    /// Mass-weighted mean of the probed velocity component (m/s); NaN with no members.
    pub fn sample<const D: usize>(&self, state: &ParticleState<D>) -> f64 {
        let (mut mass, mut momentum) = (0.0, 0.0);
        for &i in &self.members {
            let v = &state.velocity[i];
            let component = match self.component {
                ProbeComponent::Axis(k) => v[k],
                ProbeComponent::Radial => {
                    let x = &state.position[i];
                    let r = (0..D.min(2)).map(|k| x[k] * x[k]).sum::<f64>().sqrt();
                    if r > 0.0 {
                        (0..D.min(2)).map(|k| v[k] * x[k]).sum::<f64>() / r
                    } else {
                        0.0
                    }
                }
            };
            mass += state.mass[i];
            momentum += state.mass[i] * component;
        }
        momentum / mass
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probe_averages_by_mass_over_its_members() {
        let mut s = ParticleState::<2>::default();
        s.push(
            Vector::<2>::new(1.0, 0.0),
            Vector::<2>::new(2.0, 0.0),
            1.0,
            1.0,
            0.0,
            0.1,
            0,
        );
        s.push(
            Vector::<2>::new(0.0, 1.0),
            Vector::<2>::new(0.0, 5.0),
            3.0,
            1.0,
            0.0,
            0.1,
            0,
        );
        s.push(
            Vector::<2>::new(9.0, 9.0),
            Vector::<2>::new(100.0, 0.0),
            1.0,
            1.0,
            0.0,
            0.1,
            0,
        );
        let (lo, hi) = (Vector::<2>::new(-2.0, -2.0), Vector::<2>::new(2.0, 2.0));
        let radial = Probe::select("r", ProbeComponent::Radial, &s, &lo, &hi);
        assert_eq!(radial.members, vec![0, 1]);
        // Radial velocities 2 and 5 with masses 1 and 3: (2 + 15)/4.
        assert!((radial.sample(&s) - 17.0 / 4.0).abs() < 1e-12);
        let vx = Probe::select("x", ProbeComponent::Axis(0), &s, &lo, &hi);
        assert!((vx.sample(&s) - 0.5).abs() < 1e-12);
    }
}
