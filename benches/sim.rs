//! Driving and physics benchmarks: the six ds1 cases driven in both modes on
//! the noisy kinematic model; one ds1 fine case on physics with the
//! reference; one physics step among the ds1 fine colliders; building the
//! colliders of a 1000 x 1000 grid with 20 % of its cells occupied (time,
//! and the peak of live heap bytes, printed once); applying a timed event.

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};

use criterion::{Criterion, criterion_group, criterion_main};
use gridnav::World;
use gridnav::geometry::{Pose, Twist};
use gridnav::sim::{Body, DriveMode, Physics, PhysicsSetup};
use gridnav::study::{Bodies, RunQuery, run_query};
use gridnav::world::{Noise, PhysicsParams, Scene, TruthGeometry};

/// Counts live heap bytes and their peak, for the memory figure.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

#[expect(
    unsafe_code,
    reason = "a counting allocator must implement GlobalAlloc"
)]
// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
        PEAK.fetch_max(live, Ordering::Relaxed);
        // SAFETY: the caller's layout goes to the system allocator as is.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: `ptr` came from `alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

fn ds1_queries(model: Bodies) -> Vec<RunQuery> {
    let w = World::ds1();
    let mut out = Vec::new();
    for case in &w.cases {
        for mode in DriveMode::ALL {
            let mut q = RunQuery::for_case(&w, &case.name, None).unwrap();
            q.mode = mode;
            q.noise = Noise::DEFAULT;
            q.model = model;
            out.push(q);
        }
    }
    out
}

/// A 1000 x 1000 m world of 1 m cells with 20 % of its area occupied
/// (seeded): `blocks` as axis-aligned rectangles 2 to 20 m a side,
/// otherwise as single cells scattered at random (the worst case for
/// merging).
fn big_world(blocks: bool) -> World {
    use std::fmt::Write as _;
    let mut text = String::from(
        "name = \"big\"\n[bounds]\nx_min = 0.0\nx_max = 1000.0\ny_min = 0.0\ny_max = 1000.0\n[robot]\nradius = 0.3\n",
    );
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    if blocks {
        let mut filled = vec![false; 1_000_000];
        let mut area = 0;
        while area < 200_000 {
            let (w, h) = (2 + next() % 19, 2 + next() % 19);
            let (x, y) = (next() % (1000 - w), 2 + next() % (998 - h));
            let _ = writeln!(
                text,
                "[[obstacles]]\nkind = \"rect\"\nmin = [{x}.0, {y}.0]\nmax = [{}.0, {}.0]",
                x + w,
                y + h
            );
            for iy in y..y + h {
                for ix in x..x + w {
                    let i = (iy * 1000 + ix) as usize;
                    area += usize::from(!filled[i]);
                    filled[i] = true;
                }
            }
        }
    } else {
        for iy in 1..1000 {
            for ix in 0..1000 {
                if next().is_multiple_of(5) {
                    let _ = writeln!(
                        text,
                        "[[obstacles]]\nkind = \"point\"\nat = [{ix}.5, {iy}.5]"
                    );
                }
            }
        }
    }
    World::from_toml_str(&text, "big.toml").unwrap()
}

fn bench(c: &mut Criterion) {
    let w = World::ds1();
    let kinematic = ds1_queries(Bodies::Kinematic);
    c.bench_function("ds1 six cases, both modes, noisy kinematic", |b| {
        b.iter(|| {
            for q in &kinematic {
                black_box(run_query(&w, q).unwrap());
            }
        });
    });
    let mut fine = RunQuery::for_case(&w, "fine-A", None).unwrap();
    fine.model = Bodies::Both;
    let r = run_query(&w, &fine).unwrap();
    println!(
        "fine-A on physics with the reference: {:.1} s simulated",
        r.metrics.duration
    );
    c.bench_function("ds1 fine-A, physics and reference", |b| {
        b.iter(|| black_box(run_query(&w, &fine).unwrap()));
    });

    // One physics step among the ds1 fine colliders, driving in the open.
    let scene = Scene::new(&w);
    let start = Pose::new(2.45, -3.55, 0.0);
    let mut p = Physics::new(&PhysicsSetup {
        world: &w,
        scene: &scene,
        params: &w.physics,
        period: 0.02,
        start,
        seed: 1,
    })
    .unwrap();
    c.bench_function("one physics step, ds1 fine colliders", |b| {
        b.iter(|| {
            // Turn in a small circle so the robot stays in free space.
            p.step(Twist::new(0.2, 1.0), 0.02, None);
            black_box(p.pose());
        });
    });

    let origin = Pose::new(0.5, 0.5, 0.0);
    let params = PhysicsParams {
        truth: TruthGeometry::Cells { resolution: 1.0 },
        ..PhysicsParams::default()
    };
    let mut group = c.benchmark_group("colliders");
    group.sample_size(10);
    for (name, blocks) in [("scattered cells", false), ("blocks", true)] {
        let big = big_world(blocks);
        let big_scene = Scene::new(&big);
        let before = LIVE.load(Ordering::Relaxed);
        PEAK.store(before, Ordering::Relaxed);
        let setup = PhysicsSetup {
            world: &big,
            scene: &big_scene,
            params: &params,
            period: 0.1,
            start: origin,
            seed: 1,
        };
        let built = Physics::new(&setup).unwrap();
        println!(
            "1000 x 1000 grid, 20 % occupied as {name}: {} colliders, peak {:.1} MB of heap during the build, {:.1} MB kept",
            built.report().colliders,
            (PEAK.load(Ordering::Relaxed) - before) as f64 / 1e6,
            (LIVE.load(Ordering::Relaxed) - before) as f64 / 1e6
        );
        drop(built);
        group.bench_function(format!("build 1000 x 1000, 20 % occupied as {name}"), |b| {
            b.iter(|| black_box(Physics::new(&setup).unwrap()));
        });
    }
    group.finish();

    // A timed event: a 1 m x 0.5 m door appears and vanishes on the ds1
    // fine truth grid (5 x 10 voxels each time).
    let door = World::from_toml_str(
        &format!(
            "{}\n[[obstacles]]\nkind = \"rect\"\nid = \"door\"\nmin = [0.0, 0.0]\nmax = [1.0, 0.5]\npresent = false\n[[events]]\nobstacle = \"door\"\naction = \"appear\"\nat = 1.0\n",
            gridnav::world::DS1_TOML
        ),
        "ds1-door.toml",
    )
    .unwrap();
    let scene = Scene::new(&door);
    let mut p = Physics::new(&PhysicsSetup {
        world: &door,
        scene: &scene,
        params: &door.physics,
        period: 0.1,
        start,
        seed: 1,
    })
    .unwrap();
    let mut on = Scene::new(&door);
    on.advance(1.0, start.point());
    c.bench_function(
        "two timed events applied (appear then vanish, 50 voxels each)",
        |b| {
            b.iter(|| {
                black_box(p.sync(&on));
                black_box(p.sync(&scene));
            });
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
