//! The progress doors the binary's bars are drawn from: `scen_job`,
//! `tune` and the PNG pass call back once a step, counting up to their
//! total (the bars themselves draw only on a terminal).

use std::sync::Mutex;

use gridnav::study::sweep::{Seeds, SweepFile};

use crate::support::data;

#[test]
fn scen_calls_back_once_a_query_up_to_the_total() {
    let m = data().join("movingai");
    let ticks = Mutex::new(Vec::new());
    let job = gridnav::study::scen_job(
        (
            &m.join("maps/dao/arena.map"),
            &m.join("scenarios/dao/arena.map.scen"),
        ),
        (
            7,
            gridnav::plan::CostModel::Octile.default_heuristic(),
            gridnav::plan::Algorithm::AStar,
        ),
        &|done, total| ticks.lock().unwrap().push((done, total)),
    )
    .unwrap();
    let ticks = ticks.into_inner().unwrap();
    let n = job.outcomes.len() as u64;
    assert!(n > 1);
    let want: Vec<(u64, u64)> = (1..=n).map(|k| (k, n)).collect();
    assert_eq!(ticks, want);
}

#[test]
fn tune_calls_back_once_a_run() {
    let world = gridnav::World::ds1();
    let spec = SweepFile {
        cases: Some(vec!["fine-A".into()]),
        kp_v: Some(vec![1.0, 1.5]),
        seeds: Some(Seeds::Range("1..2".into())),
        model: Some("physics".into()),
        ..SweepFile::default()
    }
    .resolve(&world)
    .unwrap();
    let ticks = Mutex::new(0u64);
    let scores =
        gridnav::study::sweep::tune(&world, &spec, 2, &|| *ticks.lock().unwrap() += 1).unwrap();
    assert_eq!(scores.len(), 2);
    assert_eq!(ticks.into_inner().unwrap(), spec.len());
}

#[test]
fn the_png_pass_calls_back_once_a_figure() {
    let mut out = gridnav::output::Outputs::new();
    let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="10"><rect width="20" height="10" fill="red"/></svg>"#;
    for k in 0..5 {
        out.add(format!("f{k}.svg"), svg.to_vec());
    }
    let seen = Mutex::new(Vec::new());
    let n = out
        .add_pngs_with(&|done, total| seen.lock().unwrap().push((done, total)))
        .unwrap();
    assert_eq!(n, 5);
    let mut seen = seen.into_inner().unwrap();
    seen.sort_unstable();
    assert_eq!(seen, (1..=5).map(|k| (k, 5)).collect::<Vec<_>>());
}
