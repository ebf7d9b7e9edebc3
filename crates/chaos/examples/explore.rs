use choreo_chaos::*;
fn main() {
    let dir = std::path::PathBuf::from("/work/shared/mocap/cmu-ballet");
    let clip = choreo_motion::asf::read_asf_amc(&dir.join("05.asf"), &dir.join("05_02.amc"), 120.0)
        .unwrap();
    for kind in [
        UnitKind::Frame,
        UnitKind::parse("move").unwrap(),
        UnitKind::parse("move:0.3").unwrap(),
        UnitKind::Chunk(10),
    ] {
        let units = units_of(&clip, &kind).unwrap();
        println!("{} units: {}", kind.name(), units.len());
        if kind.name().starts_with("move") {
            println!("{:?}", units.iter().map(|r| r.len()).collect::<Vec<_>>());
        }
    }
    let args: Vec<String> = std::env::args().collect();
    let sys = System::from_name(args.get(1).map(|s| s.as_str()).unwrap_or("lorenz"), None).unwrap();
    for n in [1123usize, 120] {
        let w = Wrapping::new(sys, n);
        let labels = sample_trajectory(&w.system, w.reference_ic, &w.sampling, n).unwrap();
        let switches = labels
            .windows(2)
            .filter(|p| p[0][0].signum() != p[1][0].signum())
            .count();
        println!(
            "N={n} stride={} T={} x-sign switches {switches}",
            w.sampling.stride,
            n as f64 * w.sampling.sample_interval()
        );
        for m in Mapping::ALL {
            let v = Varier::new(w, n, m).unwrap();
            let rows = v
                .sweep(&[1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1, 3e-1, 1.0], n)
                .unwrap();
            for r in rows {
                let a = r.analysis;
                println!(
                    "{:>10} {:>8} kept {:.3} open {:>5} bnd {:>4} distinct {:>5} run {:>5}",
                    m.name(),
                    r.x_offset,
                    a.fraction_kept,
                    a.opening,
                    a.boundaries,
                    a.distinct_units,
                    a.longest_run
                );
            }
        }
    }
}
