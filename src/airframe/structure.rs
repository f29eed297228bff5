//! A stick model ready for assembly: nodes, beam elements, rigid links and
//! lumped masses (CONM2-like: mass, offset, inertia about its own centre).
//!
//! Rigid links are eliminated rather than penalised: a tied node's six DOFs
//! are `u = u_m + θ_m × r`, `θ = θ_m` of its master, so K and M are
//! assembled directly on the independent DOFs.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

use super::beam::{self, Mat12, Part, Section};
use super::geom::{self, M3, V3};

/// A beam element between two nodes.
#[derive(Debug, Clone)]
pub struct Element {
    pub nodes: [usize; 2],
    /// Rows: the local axes x′, y′, z′ in global coordinates.
    pub frame: M3,
    pub section: Section,
    /// Index into [`Structure::components`].
    pub component: usize,
}

/// A concentrated mass hung on a node.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeMass {
    pub node: usize,
    pub mass: f64,
    /// Its centre of mass (global).
    pub at: V3,
    /// Inertia about its own centre, global axes.
    pub inertia: M3,
    /// What the mass is (for the mass breakdown).
    pub group: String,
}

/// A component and the side it is on.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    pub name: String,
    /// −1 for the mirror image, +1 otherwise.
    pub side: i8,
}

/// The assembled-to-be structure.
#[derive(Debug, Clone, Default)]
pub struct Structure {
    pub nodes: Vec<V3>,
    pub node_component: Vec<usize>,
    /// Masters of rigidly tied nodes (resolved to an independent node by [`Structure::dofs`]).
    pub tied: Vec<Option<usize>>,
    /// Clamped nodes (no DOFs; for test cases such as cantilevers).
    pub clamped: Vec<bool>,
    pub elements: Vec<Element>,
    pub masses: Vec<NodeMass>,
    pub components: Vec<Component>,
}

/// The independent DOF numbering.
#[derive(Debug, Clone)]
pub struct Dofs {
    /// For each node: its independent master node.
    pub master: Vec<usize>,
    /// For each independent node, its first DOF; `None` for tied and clamped nodes.
    pub first: Vec<Option<usize>>,
    pub count: usize,
}

type Mat6 = Matrix6<f64>;

impl Structure {
    /// Adds a node and returns its index.
    pub fn add_node(&mut self, at: V3, component: usize) -> usize {
        self.nodes.push(at);
        self.node_component.push(component);
        self.tied.push(None);
        self.clamped.push(false);
        self.nodes.len() - 1
    }

    /// Ties `node` rigidly to `master`.
    pub fn tie(&mut self, node: usize, master: usize) {
        if node != master {
            self.tied[node] = Some(master);
        }
    }

    /// Numbers the independent DOFs, following chains of ties.
    pub fn dofs(&self) -> Dofs {
        let n = self.nodes.len();
        let mut master = vec![0; n];
        for (i, m) in master.iter_mut().enumerate() {
            let mut j = i;
            let mut steps = 0;
            while let Some(k) = self.tied[j] {
                j = k;
                steps += 1;
                if steps > n {
                    break; // a cycle of ties: treat the last as independent
                }
            }
            *m = j;
        }
        let mut first = vec![None; n];
        let mut count = 0;
        for i in 0..n {
            if master[i] == i && !self.clamped[i] {
                first[i] = Some(count);
                count += 6;
            }
        }
        Dofs {
            master,
            first,
            count,
        }
    }

    /// `u_node = T u_master` for a node.
    fn node_transform(&self, d: &Dofs, node: usize) -> (Option<usize>, Mat6) {
        let m = d.master[node];
        let r = geom::sub(self.nodes[node], self.nodes[m]);
        // u = u_m − [r]× θ_m, θ = θ_m.
        let mut t = Mat6::identity();
        t.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&-Vector3::from(r).cross_matrix());
        (d.first[m], t)
    }

    /// Element length.
    pub fn length(&self, e: &Element) -> f64 {
        geom::norm(geom::sub(self.nodes[e.nodes[1]], self.nodes[e.nodes[0]]))
    }

    /// Dense stiffness and mass matrices on the independent DOFs (row-major).
    pub fn assemble(&self, d: &Dofs) -> (Vec<f64>, Vec<f64>) {
        let n = d.count;
        let mut k = vec![0.0; n * n];
        let mut m = vec![0.0; n * n];
        for e in &self.elements {
            let kl = beam::local_stiffness(&e.section, self.length(e));
            let kg = beam::to_global(&kl, &e.frame);
            let (a0, ta) = self.node_transform(d, e.nodes[0]);
            let (b0, tb) = self.node_transform(d, e.nodes[1]);
            scatter12(&mut k, n, &kg, [(a0, &ta), (b0, &tb)]);
        }
        for pm in &self.masses {
            let mm = mass6(pm, self.nodes[pm.node]);
            let (Some(a0), ta) = self.node_transform(d, pm.node) else {
                continue;
            };
            let tm = ta.transpose() * (mm * ta);
            for i in 0..6 {
                for j in 0..6 {
                    m[(a0 + i) * n + a0 + j] += tm[(i, j)];
                }
            }
        }
        (k, m)
    }

    /// The displacements (6 per node, global axes) of every node for a
    /// vector on the independent DOFs.
    pub fn expand(&self, d: &Dofs, q: &[f64]) -> Vec<[f64; 6]> {
        (0..self.nodes.len())
            .map(|i| {
                let (a0, t) = self.node_transform(d, i);
                let Some(a0) = a0 else { return [0.0; 6] };
                (t * Vector6::from_column_slice(&q[a0..a0 + 6])).into()
            })
            .collect()
    }

    /// Strain energy of a displacement field per element and stiffness part.
    pub fn energy_parts(&self, u: &[[f64; 6]]) -> Vec<[f64; 4]> {
        self.elements
            .iter()
            .map(|e| {
                let l = self.length(e);
                let mut ul = [0.0; 12];
                for (side, &nd) in e.nodes.iter().enumerate() {
                    for blk in 0..2 {
                        let g = [u[nd][3 * blk], u[nd][3 * blk + 1], u[nd][3 * blk + 2]];
                        let loc = geom::mat_vec(&e.frame, g);
                        ul[6 * side + 3 * blk..6 * side + 3 * blk + 3].copy_from_slice(&loc);
                    }
                }
                let mut out = [0.0; 4];
                for (o, p) in out.iter_mut().zip(beam::PARTS) {
                    *o = quad(&beam::local_part(&e.section, l, p), &ul) / 2.0;
                }
                out
            })
            .collect()
    }

    /// Total mass, centre of gravity and inertia about it (global axes).
    pub fn mass_properties(&self) -> (f64, V3, M3) {
        mass_properties(&self.masses)
    }
}

/// Which index of [`beam::PARTS`] a part has.
pub fn part_index(p: Part) -> usize {
    beam::PARTS.iter().position(|q| *q == p).unwrap_or(0)
}

/// Mass, CG and inertia about the CG of a set of lumped masses.
pub fn mass_properties(masses: &[NodeMass]) -> (f64, V3, M3) {
    let total: f64 = masses.iter().map(|m| m.mass).sum();
    let mut cg = [0.0; 3];
    for m in masses {
        cg = geom::add(cg, geom::scale(m.at, m.mass));
    }
    if total > 0.0 {
        cg = geom::scale(cg, 1.0 / total);
    }
    let mut j = [[0.0; 3]; 3];
    for m in masses {
        let p = geom::point_inertia(m.mass, geom::sub(m.at, cg));
        for a in 0..3 {
            for b in 0..3 {
                j[a][b] += m.inertia[a][b] + p[a][b];
            }
        }
    }
    (total, cg, j)
}

fn quad(k: &Mat12, u: &[f64; 12]) -> f64 {
    let mut s = 0.0;
    for i in 0..12 {
        for j in 0..12 {
            s += u[i] * k[(i, j)] * u[j];
        }
    }
    s
}

/// The 6×6 mass matrix at a node of a mass whose centre is at `at`.
fn mass6(pm: &NodeMass, node: V3) -> Mat6 {
    let r = geom::sub(pm.at, node);
    let s = Vector3::from(r).cross_matrix() * pm.mass;
    let p = geom::point_inertia(pm.mass, r);
    let mut mm = Mat6::zeros();
    // u_p = u − [r]× θ
    mm.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * pm.mass));
    mm.fixed_view_mut::<3, 3>(0, 3).copy_from(&-s);
    mm.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
    mm.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&Matrix3::from_fn(|i, j| pm.inertia[i][j] + p[i][j]));
    mm
}

/// Adds `Aᵀ K A` of an element to the global matrix, `A = diag(T_a, T_b)`.
fn scatter12(g: &mut [f64], n: usize, kg: &Mat12, ends: [(Option<usize>, &Mat6); 2]) {
    let mut a = SMatrix::<f64, 12, 12>::zeros();
    for (b, (_, t)) in ends.iter().enumerate() {
        a.fixed_view_mut::<6, 6>(6 * b, 6 * b).copy_from(t);
    }
    let k = a.transpose() * (kg * a);
    for (ea, (ra, _)) in ends.iter().enumerate() {
        let Some(ra) = ra else { continue };
        for (eb, (rb, _)) in ends.iter().enumerate() {
            let Some(rb) = rb else { continue };
            for i in 0..6 {
                for j in 0..6 {
                    g[(ra + i) * n + rb + j] += k[(6 * ea + i, 6 * eb + j)];
                }
            }
        }
    }
}
