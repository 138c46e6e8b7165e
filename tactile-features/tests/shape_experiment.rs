//! Not a test: `cargo test -p tactile-features --test shape_experiment -- --ignored --nocapture`
//! prints how often the shape estimator is right over rotations, for each T and grid.
mod common;
use common::*;
use tactile_features::{ShapeClass, ShapeParams, estimate_shape};

#[test]
#[ignore]
fn sweep() {
    let grids = [
        ("1x1mm", 1.0, 1.0),
        ("2x2mm (paper fine scan)", 2.0, 2.0),
        ("3x5mm (paper)", 3.0, 5.0),
    ];
    for (gname, px, py) in grids {
        let cols = (100.0 / px) as usize + 1;
        let rows = (100.0 / py) as usize + 1;
        let c = [50.0, 50.0];
        let tl: Vec<f64> = std::env::var("TS")
            .map(|v| v.split(',').map(|x| x.parse().unwrap()).collect())
            .unwrap_or(vec![1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 30.0]);
        let nb: f64 = std::env::var("NB")
            .map(|v| v.parse().unwrap())
            .unwrap_or(ShapeParams::default().neighbourhood);
        let mt: f64 = std::env::var("MT")
            .map(|v| v.parse().unwrap())
            .unwrap_or(ShapeParams::default().min_turn_deg);
        for t in tl {
            let params = ShapeParams {
                t_percent: t,
                neighbourhood: nb,
                min_turn_deg: mt,
                ..ShapeParams::default()
            };
            let mut line = format!("{gname:>24} T={t:>4} nb={nb} mt={mt}:");
            for (sname, want) in [
                ("circle", ShapeClass::Circle),
                ("triangle", ShapeClass::Triangle),
                ("square", ShapeClass::Square),
                ("pentagon", ShapeClass::Pentagon),
            ] {
                let mut ok = 0;
                let mut got = Vec::new();
                let n = 24;
                for k in 0..n {
                    let rot = k as f64 * 0.261799 + 0.05;
                    let poly = match sname {
                        "circle" => circle(30.0, c),
                        "triangle" => right_triangle(50.0, c, rot),
                        "square" => regular(4, 20.0 * 2f64.sqrt(), c, rot),
                        _ => regular(5, 20.0 / (2.0 * (36f64).to_radians().sin()), c, rot),
                    };
                    let (mask, scan) = scan_of(&poly, cols, rows, px, py);
                    match estimate_shape(&mask, &scan, &params) {
                        Ok(e) => {
                            if e.shape == want {
                                ok += 1
                            };
                            got.push(e.sharp_edges)
                        }
                        Err(_) => got.push(99),
                    }
                }
                line += &format!(" {sname} {ok}/{n} {got:?}");
            }
            println!("{line}");
        }
    }
}

#[test]
#[ignore]
fn detail() {
    let c = [50.0, 50.0];
    for (px, py) in [(3.0, 5.0), (2.0, 2.0)] {
        let cols = (100.0 / px) as usize + 1;
        let rows = (100.0 / py) as usize + 1;
        for rot in [0.05, 0.3, 0.6] {
            for (name, poly) in [
                ("circle", circle(30.0, c)),
                ("square", regular(4, 20.0 * 2f64.sqrt(), c, rot)),
                ("pentagon", regular(5, 17.013, c, rot)),
            ] {
                let (mask, scan) = scan_of(&poly, cols, rows, px, py);
                let e = estimate_shape(&mask, &scan, &ShapeParams::default()).unwrap();
                println!(
                    "{px}x{py} {name} rot {rot}: n_outline {} simplified {:?}",
                    e.outline.len(),
                    e.simplified
                );
                println!(
                    "   fill {:?}",
                    e.fill
                        .iter()
                        .map(|f| (f * 100.0).round() / 100.0)
                        .collect::<Vec<_>>()
                );
                println!(
                    "   turn {:?}",
                    e.turn_deg.iter().map(|f| f.round()).collect::<Vec<_>>()
                );

                println!("   sig {:?} sharp {:?}", e.significant, e.sharp);
            }
        }
    }
}
