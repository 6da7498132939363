mod common;
use common::*;
use nalgebra::{DMatrix};
use sma_tune::*;

#[test]
fn scratch() {
    let a_all = [-3.5, -1.75, 0.0, 1.75, 3.5];
    let v5: Vec<_> = a_all.iter().map(|&a| pid_plant(a, 0.0, 1e4)).collect();
    let wt = diag_weights([1.0; 3], 1e8);
    for (name, verts) in [("5", v5), ("15", polytope15())] {
    for form in [Formulation::PerVertex, Formulation::SharedQuadratic] {
        for obj in [Objective::MinTrace { w: DMatrix::identity(3, 3) }, Objective::MinGamma { x0: nalgebra::DVector::from_row_slice(&[1.0,0.0,0.0]) }] {
        let o = LmiOptions { solver: SolverOptions { formulation: form, ..Default::default() }, ..Default::default() };
        let d = lmi_design(&verts, &wt, &obj, &o).unwrap();
        let p = d.ptilde.clone().try_inverse().unwrap();
        let mut worst: f64 = 0.0;
        for v in &verts {
            let acl = &v.a - &v.b * &d.k;
            let m = acl.transpose() * &p + &p * &acl + &wt.q + d.k.transpose() * &wt.r * &d.k;
            let scale = (&wt.q + d.k.transpose() * &wt.r * &d.k).norm();
            worst = worst.max(m.symmetric_eigenvalues().max() / scale);
        }
        println!("{name} {form:?} {}: {} it {} bound {:.9} cert resid {:.2e}", match obj { Objective::MinTrace{..} => "tr", _ => "g"}, d.status, d.iterations, d.bound, worst);
        }
    }
    }
}
