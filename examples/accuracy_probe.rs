use steering_fmu::model::*;
fn run(sys: &SteeringSystem, n_sub: usize) -> Vec<(f64,f64)> {
    let h = 1e-3; let a = 25f64.to_radians();
    let (f0, f1, tend) = (0.2f64, 2.0f64, 10.0f64);
    let path = |t: f64| a * (2.0*std::f64::consts::PI*(f0*t + 0.5*(f1-f0)/tend*t*t)).sin();
    let mut st = sys.rest_state(0.0, &KingpinMoments::default());
    let mut prev = 0.0; let mut out = vec![];
    let mut m = KingpinMoments::default();
    for k in 0..10000 {
        let t = k as f64 * h; let th = path(t);
        let speed = (th - prev)/h; prev = th;
        let o = sys.outputs(&st, Drive::Angle{angle: th, speed, acceleration: 0.0}, &m);
        out.push((o.wheel_angle_left, o.wheel_angle_right));
        m = KingpinMoments::new(-2250.0*o.wheel_angle_left, -2250.0*o.wheel_angle_right);
        st = sys.step_with_substeps(&st, Drive::Angle{angle: th, speed, acceleration: 0.0}, &m, h, n_sub).unwrap();
    }
    out
}
fn main() {
    let sys = Parameters::default().build().unwrap();
    let t = std::time::Instant::now();
    let reference = run(&sys, 1000);
    eprintln!("ref {:?}", t.elapsed());
    for n in [1usize, 2, 4, 8] {
        let t = std::time::Instant::now();
        let r = run(&sys, n);
        let el = t.elapsed();
        let err = r.iter().zip(&reference).map(|(a,b)| (a.0-b.0).abs().max((a.1-b.1).abs())).fold(0.0f64, f64::max);
        println!("substeps {n}: max err {err:e}, {:?} per step", el/10000);
    }
}
