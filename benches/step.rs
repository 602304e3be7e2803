//! One full 2-D elastic step (neighbour search, EOS and strength, the fused pair
//! loop with artificial viscosity and stress, integration) of the oscillating plate
//! at about 10k and 40k particles. Criterion's throughput is particle-steps per
//! second; divide by the thread count for the per-core figure.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use shatter_cases::load_case;
use shatter_solver::Simulation;

fn plate(nx: usize) -> Simulation<2> {
    let path = shatter_cases::default_case_dir().join("oscillating_plate.toml");
    let case = load_case(&path, None, &[format!("resolution.nx={nx}")]).expect("plate case loads");
    Simulation::new(shatter_cases::build_scene::<2>(&case)).expect("plate scene is valid")
}

fn elastic_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("elastic_plate_step");
    group.sample_size(20);
    for nx in [330, 660] {
        let mut sim = plate(nx);
        let n = sim.state.len();
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(
            format!("{n}_particles_{}_threads", rayon::current_num_threads()),
            |b| b.iter(|| sim.step(f64::INFINITY).expect("stable step")),
        );
    }
    group.finish();
}

criterion_group!(benches, elastic_step);
criterion_main!(benches);
