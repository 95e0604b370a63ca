//! Reduced moments Z(α) of the normal forces (eq. 30).

use isopack_core::ContactRecord;
use serde::Serialize;

/// Reduced moment of order `alpha` of a list of normal forces,
/// `Z(α) = ⟨N^α⟩/⟨N⟩^α` (eq. 30). `None` for an empty list or a zero mean.
///
/// Z(1) = 1; Z(2) − 1 is the squared relative width of the distribution;
/// Z(5/3) enters the rigid-limit density estimate of eq. 31.
pub fn reduced_moment(forces: &[f64], alpha: f64) -> Option<f64> {
    let first = mean(forces.iter().copied())?;
    if first == 0.0 {
        return None;
    }
    let moment = mean(forces.iter().map(|f| f.powf(alpha)))?;
    Some(moment / first.powf(alpha))
}

/// Arithmetic mean; `None` for no values.
pub(crate) fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, count) = values.fold((0.0, 0usize), |(s, k), v| (s + v, k + 1));
    (count > 0).then(|| sum / count as f64)
}

/// Friction mobilisation of a set of contacts split at a reference normal
/// force ⟨N⟩ into a strong (N > ⟨N⟩) and a weak (N ≤ ⟨N⟩) population
/// (Tables III, IV, VI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ForceSplit {
    /// Number of contacts in the set.
    pub contacts: usize,
    /// Mean normal force of the set, in a²P (N(2), N(3) of Table VI).
    pub mean_normal_force: Option<f64>,
    /// X1: fraction of the set with N > ⟨N⟩.
    pub x1: Option<f64>,
    /// M1: mean ‖T‖/N over the strong contacts.
    pub m1: Option<f64>,
    /// M2: mean ‖T‖/N over the weak contacts.
    pub m2: Option<f64>,
}

impl ForceSplit {
    /// Splits `contacts` (all with N > 0) at `reference` = ⟨N⟩.
    pub fn new<'a>(contacts: impl Iterator<Item = &'a ContactRecord>, reference: f64) -> Self {
        let mut sum_n = 0.0;
        let (mut strong, mut weak) = ((0usize, 0.0), (0usize, 0.0));
        for c in contacts {
            sum_n += c.normal_force;
            let ratio = c.tangential.length() / c.normal_force;
            let side = if c.normal_force > reference {
                &mut strong
            } else {
                &mut weak
            };
            side.0 += 1;
            side.1 += ratio;
        }
        let total = strong.0 + weak.0;
        let ratio = |(k, sum): (usize, f64)| (k > 0).then(|| sum / k as f64);
        ForceSplit {
            contacts: total,
            mean_normal_force: ratio((total, sum_n)),
            x1: ratio((total, strong.0 as f64)),
            m1: ratio(strong),
            m2: ratio(weak),
        }
    }
}
