//! The analysed network: a selection of a packing's beads and contacts
//! with the stiffnesses of the contact law.

use glam::DVec3;
use isopack_contact::HertzMindlin;
use isopack_core::Packing;

use crate::RigidityError;

/// What a bead of the packing is in the analysed network.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BeadRole {
    /// Carries its own degrees of freedom (3 translations, and 3 rotations in
    /// the frictional model).
    Free,
    /// Held fixed: its contacts constrain its neighbours but it has no
    /// degrees of freedom (walls, the fixed spheres of Fig. 10).
    Fixed,
    /// Left out with all its contacts (rattlers).
    Excluded,
}

/// Whether the cell's diagonal strains ε_α are degrees of freedom (the
/// stress-controlled periodic cell of Sec. II B) or held fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellDofs {
    /// Three strain parameters ε_α = −ΔL_α/L_α appended to U (eq. 9).
    Strained,
    /// Cell dimensions fixed: no strain degree of freedom.
    Fixed,
}

/// Which relative displacements a contact resists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactModel {
    /// Normal and tangential: 3 rows of G per contact, 6 degrees of freedom
    /// per bead (eqs. 9–11, 19).
    Frictional,
    /// Normal only, rotations dropped: 1 row per contact, 3 degrees of
    /// freedom per bead (eq. 20).
    Frictionless,
}

impl ContactModel {
    /// The model a contact law implies: frictional when µ > 0.
    pub fn of(law: &HertzMindlin) -> Self {
        if law.friction().is_frictional() {
            ContactModel::Frictional
        } else {
            ContactModel::Frictionless
        }
    }

    /// Degrees of freedom per free bead: 6 or 3.
    pub fn dofs_per_bead(self) -> usize {
        match self {
            ContactModel::Frictional => 6,
            ContactModel::Frictionless => 3,
        }
    }

    /// Rows of G per contact: 3 or 1.
    pub fn rows_per_contact(self) -> usize {
        match self {
            ContactModel::Frictional => 3,
            ContactModel::Frictionless => 1,
        }
    }
}

/// Which part of a packing is analysed, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    /// One role per bead of the packing.
    pub roles: Vec<BeadRole>,
    /// Optional mask over `Packing::contacts` (true = kept). Contacts whose
    /// beads are both fixed, or either excluded, are always dropped.
    pub contacts: Option<Vec<bool>>,
    /// Whether the strains are degrees of freedom.
    pub cell: CellDofs,
    /// Frictional or frictionless kinematics.
    pub model: ContactModel,
}

impl Selection {
    /// The backbone of a periodic packing: beads with `mask[i] == true` are
    /// free, the others (rattlers) excluded; strains are free.
    pub fn backbone(mask: &[bool], model: ContactModel) -> Self {
        Selection {
            roles: mask
                .iter()
                .map(|&kept| {
                    if kept {
                        BeadRole::Free
                    } else {
                        BeadRole::Excluded
                    }
                })
                .collect(),
            contacts: None,
            cell: CellDofs::Strained,
            model,
        }
    }

    /// Keeps only the contacts listed (indices into `Packing::contacts`, of
    /// which there are `total`), e.g. the force-carrying backbone contacts
    /// that `isopack-structure` lists.
    pub fn keep_contacts(mut self, indices: &[usize], total: usize) -> Result<Self, RigidityError> {
        let mut mask = vec![false; total];
        for &index in indices {
            *mask
                .get_mut(index)
                .ok_or(RigidityError::ContactOutOfRange { index, total })? = true;
        }
        self.contacts = Some(mask);
        Ok(self)
    }

    /// Every bead free, every contact kept, strains free.
    pub fn whole(n: usize, model: ContactModel) -> Self {
        Selection::backbone(&vec![true; n], model)
    }
}

/// One degree of freedom of U (eq. 9), named in the packing's bead numbering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Dof {
    /// Periodic displacement ũ_i along `axis` (0, 1, 2 = x, y, z).
    Translation {
        /// Bead index in the packing.
        bead: u32,
        /// Axis 0..3.
        axis: usize,
    },
    /// Rotation increment Δθ_i about `axis`.
    Rotation {
        /// Bead index in the packing.
        bead: u32,
        /// Axis 0..3.
        axis: usize,
    },
    /// Cell strain ε_α.
    Strain {
        /// Axis 0..3.
        axis: usize,
    },
}

impl Dof {
    /// The bead this degree of freedom belongs to (none for a strain).
    pub fn bead(self) -> Option<u32> {
        match self {
            Dof::Translation { bead, .. } | Dof::Rotation { bead, .. } => Some(bead),
            Dof::Strain { .. } => None,
        }
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const AXES: [char; 3] = ['x', 'y', 'z'];
        match *self {
            Dof::Translation { bead, axis } => {
                write!(f, "translation {} of bead {bead}", AXES[axis])
            }
            Dof::Rotation { bead, axis } => write!(f, "rotation {} of bead {bead}", AXES[axis]),
            Dof::Strain { axis } => write!(f, "strain {} of the cell", AXES[axis]),
        }
    }
}

/// One contact of the analysed network, with its geometry, forces and
/// stiffnesses. Bead ends are local free-bead indices (`None` when fixed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NetContact {
    /// Free-bead index of the first bead, `None` if fixed.
    pub(crate) i: Option<usize>,
    /// Free-bead index of the second bead, `None` if fixed.
    pub(crate) j: Option<usize>,
    /// Unit normal from i to j.
    pub(crate) normal: DVec3,
    /// Branch vector r_ij (i to nearest image of j), in a.
    pub(crate) branch: DVec3,
    /// Elastic normal force N, in a²P.
    pub(crate) normal_force: f64,
    /// Tangential force T exerted by i on j, in a²P.
    pub(crate) tangential: DVec3,
    /// Normal stiffness K_N(h), in aP.
    pub(crate) kn: f64,
    /// Tangential stiffness K_T(h), in aP.
    pub(crate) kt: f64,
}

impl NetContact {
    /// Distance from a bead centre to the contact point: half the centre
    /// distance, the middle of the overlap lens of equal beads. (The paper
    /// writes R = a/2; the two differ by h/2 ~ a/κ, and this choice makes
    /// rigid rotations exact mechanisms.)
    pub(crate) fn lever(&self) -> f64 {
        0.5 * self.branch.length()
    }
}

/// The force-carrying network handed to the rigidity analysis: the selected
/// beads and contacts of a packing, with the stiffnesses of the contact law.
///
/// Degrees of freedom are numbered bead by bead (free beads in packing
/// order; per bead ũ then Δθ), then the three strains (eq. 9).
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    pub(crate) model: ContactModel,
    pub(crate) cell: CellDofs,
    /// Packing index of each free bead.
    pub(crate) free: Vec<u32>,
    /// Packing index of each contact kept.
    pub(crate) record: Vec<usize>,
    pub(crate) contacts: Vec<NetContact>,
    /// Cell volume Ω, in a³.
    pub(crate) volume: f64,
    /// Number of beads of the whole packing.
    pub(crate) packing_beads: usize,
}

impl Network {
    /// Selects beads and contacts of a valid `packing` ([`Packing::validate`])
    /// and evaluates K_N(h), K_T(h) with `law` at h = 1 − |branch| (in a). A contact with h ≤ 0 gets zero
    /// stiffness (it is then a mechanism of K(1), not of G).
    pub fn new(
        packing: &Packing,
        law: &HertzMindlin,
        selection: &Selection,
    ) -> Result<Self, RigidityError> {
        packing.validate()?;
        let n = packing.n();
        check_len("bead roles", n, selection.roles.len())?;
        if let Some(mask) = &selection.contacts {
            check_len("contact mask", packing.contacts.len(), mask.len())?;
        }
        let mut local = vec![None; n];
        let mut free = Vec::new();
        for (bead, role) in selection.roles.iter().enumerate() {
            if *role == BeadRole::Free {
                local[bead] = Some(free.len());
                free.push(bead as u32);
            }
        }
        let mut record = Vec::new();
        let mut contacts = Vec::new();
        for (index, c) in packing.contacts.iter().enumerate() {
            let kept = selection.contacts.as_ref().is_none_or(|m| m[index]);
            let roles = [selection.roles[c.i as usize], selection.roles[c.j as usize]];
            if !kept || roles.contains(&BeadRole::Excluded) || roles == [BeadRole::Fixed; 2] {
                continue;
            }
            let h = c.overlap();
            let tangential = match selection.model {
                ContactModel::Frictional => c.tangential,
                ContactModel::Frictionless => DVec3::ZERO,
            };
            record.push(index);
            contacts.push(NetContact {
                i: local[c.i as usize],
                j: local[c.j as usize],
                normal: c.normal(),
                branch: c.branch,
                normal_force: c.normal_force,
                tangential,
                kn: law.normal_stiffness(h),
                kt: law.tangential_stiffness(h),
            });
        }
        Ok(Network {
            model: selection.model,
            cell: selection.cell,
            free,
            record,
            contacts,
            volume: packing.cell.volume(),
            packing_beads: n,
        })
    }

    /// The usual case: the backbone `mask` (true = kept, false = rattler)
    /// of a periodic packing with strain degrees of freedom, stiffnesses
    /// and kinematics (frictional iff µ > 0) from the packing's material.
    pub fn backbone(packing: &Packing, mask: &[bool]) -> Result<Self, RigidityError> {
        let law = HertzMindlin::new(&packing.material);
        Network::new(
            packing,
            &law,
            &Selection::backbone(mask, ContactModel::of(&law)),
        )
    }

    /// Contact model (frictional or frictionless).
    pub fn model(&self) -> ContactModel {
        self.model
    }

    /// Number of free beads n*.
    pub fn free_beads(&self) -> usize {
        self.free.len()
    }

    /// Packing index of each free bead, in degree-of-freedom order.
    pub fn free_bead_indices(&self) -> &[u32] {
        &self.free
    }

    /// Number of beads of the packing the network was cut from.
    pub fn packing_beads(&self) -> usize {
        self.packing_beads
    }

    /// Number of contacts kept, Nc.
    pub fn contacts(&self) -> usize {
        self.contacts.len()
    }

    /// Packing index (into `Packing::contacts`) of each contact kept, in row
    /// order of G.
    pub fn contact_indices(&self) -> &[usize] {
        &self.record
    }

    /// Number of strain degrees of freedom (3 or 0).
    pub fn strain_dofs(&self) -> usize {
        match self.cell {
            CellDofs::Strained => 3,
            CellDofs::Fixed => 0,
        }
    }

    /// Number of degrees of freedom Nf = 6n* + 3 (frictional) or 3n* + 3
    /// (frictionless), less 3 with a fixed cell.
    pub fn dofs(&self) -> usize {
        self.free.len() * self.model.dofs_per_bead() + self.strain_dofs()
    }

    /// Number of rows of G: 3Nc or Nc.
    pub fn rows(&self) -> usize {
        self.contacts.len() * self.model.rows_per_contact()
    }

    /// Cell volume Ω, in a³.
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// True when some bead is held fixed (then global translations are not
    /// mechanisms).
    pub fn has_fixed_beads(&self) -> bool {
        self.contacts.iter().any(|c| c.i.is_none() || c.j.is_none())
    }

    /// Names degree of freedom `index` of U in the packing's numbering
    /// (`None` beyond Nf).
    pub fn dof(&self, index: usize) -> Option<Dof> {
        (index < self.dofs()).then(|| self.name_dof(index))
    }

    /// [`Network::dof`] for an index known to be below Nf.
    pub(crate) fn name_dof(&self, index: usize) -> Dof {
        let d = self.model.dofs_per_bead();
        let bead_dofs = self.free.len() * d;
        if index >= bead_dofs {
            return Dof::Strain {
                axis: index - bead_dofs,
            };
        }
        let bead = self.free[index / d];
        match index % d {
            axis @ 0..3 => Dof::Translation { bead, axis },
            r => Dof::Rotation { bead, axis: r - 3 },
        }
    }

    /// Number of contacts of each free bead in the network.
    pub fn contact_counts(&self) -> Vec<usize> {
        let mut count = vec![0; self.free.len()];
        for c in &self.contacts {
            for b in [c.i, c.j].into_iter().flatten() {
                count[b] += 1;
            }
        }
        count
    }

    /// Mean normal stiffness over the contacts (1 if there is none or all
    /// are zero), in aP: the scale of the stated impeding stiffnesses.
    pub fn mean_normal_stiffness(&self) -> f64 {
        let sum: f64 = self.contacts.iter().map(|c| c.kn).sum();
        if sum > 0.0 {
            sum / self.contacts.len() as f64
        } else {
            1.0
        }
    }
}

fn check_len(what: &'static str, expected: usize, found: usize) -> Result<(), RigidityError> {
    if expected == found {
        Ok(())
    } else {
        Err(RigidityError::SelectionLength {
            what,
            expected,
            found,
        })
    }
}
