use kiln_reference::bloom::{BloomChain, Image, measure};
fn main() {
    let chain = BloomChain::forward_plus();
    for (w, h) in [(640usize, 360usize), (641, 361), (333, 187)] {
        let mut worst = 0.0f64;
        for i in 0..12 {
            let (x, y) = (w / 2 - 12 + 2 * i, h / 2 - 12 + (i * 7) % 24);
            let l = chain.run(&Image::impulse(w, h, x, y, [0.01; 3]));
            for im in l.down.iter().chain(&l.up) {
                worst = worst.max((measure::light(im, w, h) / 0.01 - 1.0).abs());
            }
        }
        println!("{w}x{h} light {worst:.4}");
    }
    for n in [257usize, 321, 513] {
        for amp in [0.01, 1.0, 100.0] {
            let l = chain.run(&Image::impulse(n, n, n / 2, n / 2, [amp; 3]));
            let r = l.result();
            println!(
                "n {n} amp {amp} anis {:.4}",
                measure::anisotropy(r, r.width / 2, r.height / 2)
            );
        }
    }
}
