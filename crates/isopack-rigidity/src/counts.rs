//! Counting relations of Sec. II C 2 and IV D 3: eq. 19 (or 20) and the
//! backbone coordination numbers of eqs. 34–35.

/// Indeterminacy of a backbone and the coordination numbers derived from
/// it (eqs. 19, 34, 35).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Indeterminacy {
    /// Beads of the whole packing, n.
    pub beads: usize,
    /// Beads of the backbone, n(1 − x0).
    pub backbone_beads: usize,
    /// Contacts of the backbone.
    pub backbone_contacts: usize,
    /// Divalent backbone beads, x2·n.
    pub divalent_beads: usize,
    /// Degrees of freedom of the backbone, N*_f.
    pub dofs: usize,
    /// Mechanisms k.
    pub mechanisms: usize,
    /// States of self-stress h.
    pub self_stresses: usize,
}

impl Indeterminacy {
    /// Rattler fraction x0.
    pub fn x0(&self) -> f64 {
        1.0 - self.backbone_beads as f64 / self.beads as f64
    }

    /// Fraction x2 of divalent beads (over all n beads).
    pub fn x2(&self) -> f64 {
        self.divalent_beads as f64 / self.beads as f64
    }

    /// Backbone coordination number z* = 2Nc/(n(1 − x0)).
    pub fn z_star(&self) -> f64 {
        2.0 * self.backbone_contacts as f64 / self.backbone_beads as f64
    }

    /// Degree of force indeterminacy per backbone degree of freedom, h/N*_f.
    pub fn h_per_dof(&self) -> f64 {
        self.self_stresses as f64 / self.dofs as f64
    }

    /// z*_0 = 4 − 2x2/(3(1 − x0)) (eq. 34): the frictional backbone
    /// coordination at which h vanishes.
    pub fn z_star_0(&self) -> f64 {
        4.0 - self.divalent_correction()
    }

    /// Corrected coordination z** = z* + 2x2/(3(1 − x0)) (eq. 34), with
    /// h/N*_f ≈ (z** − 4)/4.
    pub fn z_star_star(&self) -> f64 {
        self.z_star() + self.divalent_correction()
    }

    /// Global coordination without force indeterminacy,
    /// z0 = 4(1 − x0) − 2x2/3 (eq. 35).
    pub fn z0(&self) -> f64 {
        4.0 * (1.0 - self.x0()) - 2.0 * self.x2() / 3.0
    }

    /// Eq. 34's estimate (z** − 4)/4 of h/N*_f (neglects the 3 of N*_f and
    /// of k).
    pub fn h_per_dof_eq34(&self) -> f64 {
        (self.z_star_star() - 4.0) / 4.0
    }

    fn divalent_correction(&self) -> f64 {
        2.0 * self.x2() / (3.0 * (1.0 - self.x0()))
    }
}
