//! `model.png`: a 128 x 128 icon showing the valve's OP-MV loop against the ideal diagonal.

use std::error::Error;

const SIZE: usize = 128;
const MARGIN: f64 = 10.0;

struct Canvas {
    rgba: Vec<u8>,
}

impl Canvas {
    fn new() -> Self {
        Self {
            rgba: [255u8, 255, 255, 255].repeat(SIZE * SIZE),
        }
    }

    fn dot(&mut self, x: i64, y: i64, colour: [u8; 3]) {
        if (0..SIZE as i64).contains(&x) && (0..SIZE as i64).contains(&y) {
            let i = 4 * (y as usize * SIZE + x as usize);
            self.rgba[i..i + 3].copy_from_slice(&colour);
        }
    }

    /// A line `width` pixels thick, drawn as dots along its length.
    fn line(&mut self, from: (f64, f64), to: (f64, f64), width: i64, colour: [u8; 3]) {
        let steps = ((to.0 - from.0).abs().max((to.1 - from.1).abs()) * 2.0)
            .ceil()
            .max(1.0) as usize;
        for s in 0..=steps {
            let f = s as f64 / steps as f64;
            let (x, y) = (from.0 + (to.0 - from.0) * f, from.1 + (to.1 - from.1) * f);
            for dx in 0..width {
                for dy in 0..width {
                    self.dot(x.round() as i64 + dx, y.round() as i64 + dy, colour);
                }
            }
        }
    }
}

/// Percent of travel to pixels, MV up.
fn pixel(op: f64, mv: f64) -> (f64, f64) {
    let span = SIZE as f64 - 2.0 * MARGIN;
    (
        MARGIN + op / 100.0 * span,
        SIZE as f64 - MARGIN - mv / 100.0 * span,
    )
}

pub fn model_png(points: &[(f64, f64)]) -> Result<Vec<u8>, Box<dyn Error>> {
    let mut canvas = Canvas::new();
    let grey = [170, 170, 170];
    let (lo, hi) = (pixel(0.0, 0.0), pixel(100.0, 100.0));
    for (a, b) in [((lo.0, lo.1), (hi.0, lo.1)), ((lo.0, lo.1), (lo.0, hi.1))] {
        canvas.line(a, b, 2, [60, 60, 60]);
    }
    canvas.line(lo, hi, 1, grey);
    for pair in points.windows(2) {
        canvas.line(
            pixel(pair[0].0, pair[0].1),
            pixel(pair[1].0, pair[1].1),
            3,
            [31, 119, 180],
        );
    }
    let mut png = Vec::new();
    let mut encoder = png::Encoder::new(&mut png, SIZE as u32, SIZE as u32);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(&canvas.rgba)?;
    Ok(png)
}
