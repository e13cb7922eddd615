//! scratch
use sweep::coverage::{Lanes, LanesParams};
use sweep::sim::mission::MissionBuilder;
fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (robot, t0, t1, every) = (args[0] as usize, args[1], args[2], args[3]);
    let mut m = MissionBuilder::paper_office()
        .unwrap()
        .seed(0)
        .coverage(|_| Box::new(Lanes::new(LanesParams::at_speed(0.25)).unwrap()))
        .build()
        .unwrap();
    let mut next = t0;
    while !m.is_finished() && m.time() < t1 {
        m.step().unwrap();
        let t = m.time();
        if t >= next {
            next += every;
            let p: Vec<_> = m.poses().collect();
            let e: Vec<_> = m.estimates().collect();
            let plan: Vec<_> = m.plan().collect();
            println!(
                "t {t:.1} true ({:.3},{:.3},{:.2}) est ({:.3},{:.3},{:.2}) {:?}",
                p[robot].x,
                p[robot].y,
                p[robot].theta,
                e[robot].x,
                e[robot].y,
                e[robot].theta,
                plan[robot]
            );
        }
    }
}
