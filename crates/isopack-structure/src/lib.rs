//! Contact-network and geometric metrics of isopack packings.
//!
//! What it does:
//! - [`Backbone::identify`]: force-carrying contacts (elastic normal force
//!   above a [`Threshold`], by default 1e-4 a²P, the paper's equilibrium
//!   force tolerance) and the iterative rattler removal of Sec. III E 1 and
//!   IV B (fewer than 4 force-carrying contacts without friction, fewer than
//!   2 with friction), leaving the backbone.
//! - [`NetworkMetrics`]: on the backbone, `z = 2N_c/n`, `z* = z/(1 − x0)`
//!   (Sec. III E 3), x0, x2, the distribution x_i of definition I (Tables
//!   II, V), the moments Z(α) = ⟨N^α⟩/⟨N⟩^α of eq. 30 (Z(2), Z(5/3)), the
//!   pressure of eq. 22, and the friction mobilisation X1, M1, M2 overall and
//!   per valence (Tables III, IV, VI).
//! - [`ContactMotifs`]: triangles and tetrahedra of backbone contacts
//!   (Sec. III F 3); [`force_distribution`] P(f), f = N/⟨N⟩ (Figs. 2, 11).
//! - [`pair_correlation`] g(r) on 1 ≤ r/a ≤ 2 (Figs. 3, 5) and
//!   [`gap_coordination`] z(h) (Figs. 4, 6–9), for all beads (definition I)
//!   or a selection such as the backbone (definition III), and
//!   [`fit_power_law`] for `z(h) = B + A h^β` (eq. 32).
//! - [`bond_order`]: bonds closer than dc, Steinhardt Q4/Q6 local and global
//!   (eqs. 25–26), crystalline bonds (eqs. 27–28), crystalline beads and
//!   the mass-averaged size of their clusters (Table I), and the local
//!   (Q4, Q6) classification of Tables VII–VIII
//!   ([`local_environment_fraction`], [`most_frequent_environment`]).
//! - [`settle_rattlers`]: definition II of Tables II and V (Sec. III E 1),
//!   rattlers fixed onto the frozen backbone by the quasi-static limit of
//!   the paper's MD (constant random force, frictionless rigid contacts,
//!   overdamped), one by one and then all at once, until each rattler's
//!   contact forces balance its own.
//!
//! ```
//! use isopack_core::{fcc, Beads, ContactRecord, Friction, Material, Packing};
//! use isopack_structure::NetworkMetrics;
//!
//! // FCC at contact (Φ = π/(3√2)) with every nearest-neighbour contact at N = 1.
//! let (cell, s) = fcc(2, 1.0, std::f64::consts::PI / (3.0 * 2f64.sqrt())).unwrap();
//! let mut contacts = Vec::new();
//! for i in 0..s.len() {
//!     for j in i + 1..s.len() {
//!         let branch = cell.separation(s[i], s[j]);
//!         if branch.length() < 1.0 + 1e-9 {
//!             let (i, j) = (i as u32, j as u32);
//!             contacts.push(ContactRecord { i, j, branch, normal_force: 1.0, tangential: Default::default() });
//!         }
//!     }
//! }
//! let material = Material::from_kappa(39000.0, 0.3, Friction::None, 0.98).unwrap();
//! let packing = Packing { cell, beads: Beads::at_rest(s), contacts, material };
//! let (backbone, metrics) = NetworkMetrics::of_packing(&packing).unwrap();
//! assert!(backbone.rattlers.is_empty());
//! assert_eq!(metrics.z_star, Some(12.0));
//! ```
//!
//! What it does not: no dynamics and no rigidity analysis (positive
//! definiteness of the backbone stiffness matrix is `isopack-rigidity`'s);
//! no file access, no printing.

mod backbone;
mod distributions;
mod error;
mod harmonics;
mod moments;
mod motifs;
mod network;
mod order;
mod pair_correlation;
mod pairs;
mod settle;
mod threshold;

pub use backbone::Backbone;
pub use distributions::{fit_power_law, force_distribution, ForceDistribution, PowerLaw};
pub use error::StructureError;
pub use moments::{reduced_moment, ForceSplit};
pub use motifs::ContactMotifs;
pub use network::{NetworkMetrics, ValenceForces};
pub use order::{
    bond_order, local_environment_fraction, most_frequent_environment, steinhardt_q, BondOrder,
    BondOrderParams,
};
pub use pair_correlation::{gap_coordination, pair_correlation, PairCorrelation, RadialBins};
pub use settle::{settle_rattlers, settle_rattlers_under, SettleParams, Settled};
pub use threshold::Threshold;
