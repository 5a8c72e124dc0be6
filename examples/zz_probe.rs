use h2hev::vehicle::params::VehicleParams;
fn main() {
    for path in std::env::args().skip(1) {
        let p = VehicleParams::load(std::path::Path::new(&path)).unwrap();
        let e = &p.engine;
        let a: Vec<String> = [
            (200.0, 20.0, 0.20),
            (200.0, 45.0, 0.32),
            (200.0, 100.0, 0.40),
            (200.0, 300.0, 0.44),
            (352.0, 150.0, 0.365),
        ]
        .iter()
        .map(|&(w, t, x)| format!("η({w},{t})={:.4} (anchor {x})", e.efficiency(w, t).unwrap()))
        .collect();
        let mut best: f64 = 0.0;
        let mut at = (0.0, 0.0);
        for i in 0..=105 {
            let w = 105.0 + 5.0 * i as f64;
            let tm = e.max_torque(w).unwrap();
            for j in 1..=100 {
                let t = tm * j as f64 / 100.0;
                let v = e.efficiency(w, t).unwrap();
                if v > best {
                    best = v;
                    at = (w, t);
                }
            }
        }
        let c: Vec<String> = [105.0, 150.0, 200.0, 300.0, 400.0, 450.0]
            .iter()
            .map(|&w| {
                let t = (0..3000)
                    .map(|j| j as f64 * 0.1)
                    .find(|&t| e.nox_rate_gps(w, t).unwrap() > 2e-3)
                    .unwrap();
                format!("{w}:{t:.1}")
            })
            .collect();
        println!("{path}\n  {}\n  peak {best:.4} at {at:?}\n  2 mg/s contour {}\n  NOx 352/153 {:.2} mg/s, 352/100 {:.3} mg/s", a.join(", "), c.join(" "),
            e.nox_rate_gps(352.0, 153.0).unwrap()*1e3, e.nox_rate_gps(352.0, 100.0).unwrap()*1e3);
    }
}
