//! A small depth-buffered raster of shaded spheres, for `dump image`, written as PPM, PNG
//! or JPEG. Pixel (0, 0) is the bottom-left corner, as in LAMMPS's image plane; the files
//! are written top row first.

use std::io::Write;

/// The file format, from the name's suffix as LAMMPS picks it (`.jpg`/`.jpeg`, `.png`,
/// anything else PPM).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    Ppm,
    Png,
    Jpeg,
}

impl ImageFormat {
    pub fn from_name(name: &str) -> ImageFormat {
        // LAMMPS checks the exact spellings .jpg .JPG .jpeg .JPEG .png .PNG, after at
        // least one other character
        let is = |suffix: &str| {
            name.len() > suffix.len()
                && (name.ends_with(suffix) || name.ends_with(&suffix.to_ascii_uppercase()))
        };
        if is(".jpg") || is(".jpeg") {
            ImageFormat::Jpeg
        } else if is(".png") {
            ImageFormat::Png
        } else {
            ImageFormat::Ppm
        }
    }
}

/// An RGB image with a depth per pixel (distance from the viewer; `f64::INFINITY` where
/// nothing was drawn).
pub struct Raster {
    pub width: usize,
    pub height: usize,
    rgb: Vec<[f64; 3]>,
    depth: Vec<f64>,
    /// Specular strength (LAMMPS's `shiny`, 0..1).
    pub shiny: f64,
}

/// Light from the upper left, in front of the picture (viewer at +z).
const KEY_LIGHT: [f64; 3] = [-0.45, 0.5, 0.74];
const FILL_LIGHT: [f64; 3] = [0.5, 0.0, 0.87];

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Raster {
    pub fn new(width: usize, height: usize, background: [f64; 3]) -> Raster {
        Raster {
            width,
            height,
            rgb: vec![background; width * height],
            depth: vec![f64::INFINITY; width * height],
            shiny: 1.0,
        }
    }

    /// A sphere centred on pixel position (`px`, `py`) with a radius of `r` pixels, its
    /// centre at `depth` from the viewer and `world_r` its radius in the depth's units.
    /// `gloss`: with the specular highlight (atoms), or matte (box lines, whose row of
    /// highlights would read as a second line).
    #[allow(clippy::too_many_arguments)]
    pub fn sphere(
        &mut self,
        px: f64,
        py: f64,
        r: f64,
        depth: f64,
        world_r: f64,
        color: [f64; 3],
        gloss: bool,
    ) {
        if !(px.is_finite() && py.is_finite() && r.is_finite() && depth.is_finite()) || r <= 0.0 {
            return;
        }
        // a sub-pixel sphere still shows as one pixel
        let r = r.max(0.5);
        let (w, h) = (self.width as f64, self.height as f64);
        if px + r < 0.0 || py + r < 0.0 || px - r > w || py - r > h {
            return;
        }
        let x0 = (px - r).floor().max(0.0) as usize;
        let x1 = ((px + r).ceil().min(w - 1.0)).max(0.0) as usize;
        let y0 = (py - r).floor().max(0.0) as usize;
        let y1 = ((py + r).ceil().min(h - 1.0)).max(0.0) as usize;
        let halfway = normalize([KEY_LIGHT[0], KEY_LIGHT[1], KEY_LIGHT[2] + 1.0]);
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                // pixel (ix, iy) samples the point (ix, iy), as in LAMMPS, relative to the
                // sphere's centre, in radii
                let sx = (ix as f64 - px) / r;
                let sy = (iy as f64 - py) / r;
                let q = sx * sx + sy * sy;
                if q > 1.0 {
                    continue;
                }
                let sz = (1.0 - q).sqrt();
                let d = depth - sz * world_r;
                let k = iy * self.width + ix;
                if d >= self.depth[k] {
                    continue;
                }
                self.depth[k] = d;
                let n = [sx, sy, sz];
                let diffuse = 0.9 * dot(n, KEY_LIGHT).max(0.0) + 0.45 * dot(n, FILL_LIGHT).max(0.0);
                let specular = if gloss {
                    self.shiny * dot(n, halfway).max(0.0).powf(16.0 * self.shiny.max(0.05))
                } else {
                    0.0
                };
                let mut c = [0.0; 3];
                for (ch, out) in c.iter_mut().enumerate() {
                    *out = (color[ch] * diffuse + 0.9 * specular).clamp(0.0, 1.0);
                }
                self.rgb[k] = c;
            }
        }
    }

    /// Bytes of the picture, top row first, 3 per pixel.
    pub fn rgb_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.width * self.height * 3);
        for row in (0..self.height).rev() {
            for px in &self.rgb[row * self.width..(row + 1) * self.width] {
                for ch in px {
                    // LAMMPS truncates (0.999 → 254)
                    out.push((ch * 255.0) as u8);
                }
            }
        }
        out
    }

    /// The picture as a file of `format`.
    pub fn encode(&self, format: ImageFormat) -> std::io::Result<Vec<u8>> {
        let bytes = self.rgb_bytes();
        let (w, h) = (self.width, self.height);
        let other = |e: String| std::io::Error::other(e);
        match format {
            ImageFormat::Ppm => {
                let mut out = format!("P6\n{w} {h}\n255\n").into_bytes();
                out.extend_from_slice(&bytes);
                Ok(out)
            }
            ImageFormat::Png => {
                let mut out = Vec::new();
                let mut enc = png::Encoder::new(&mut out, w as u32, h as u32);
                enc.set_color(png::ColorType::Rgb);
                enc.set_depth(png::BitDepth::Eight);
                let mut wr = enc.write_header().map_err(|e| other(e.to_string()))?;
                wr.write_image_data(&bytes)
                    .map_err(|e| other(e.to_string()))?;
                wr.finish().map_err(|e| other(e.to_string()))?;
                Ok(out)
            }
            ImageFormat::Jpeg => {
                let (w16, h16) = (
                    u16::try_from(w).map_err(|_| other("JPEG width above 65535".into()))?,
                    u16::try_from(h).map_err(|_| other("JPEG height above 65535".into()))?,
                );
                let mut out = Vec::new();
                // LAMMPS writes quality 100
                jpeg_encoder::Encoder::new(&mut out, 100)
                    .encode(&bytes, w16, h16, jpeg_encoder::ColorType::Rgb)
                    .map_err(|e| other(e.to_string()))?;
                Ok(out)
            }
        }
    }

    /// Write the picture to `path` in `format`.
    pub fn write(&self, path: &str, format: ImageFormat) -> std::io::Result<()> {
        let bytes = self.encode(format)?;
        let mut f = std::fs::File::create(path)?;
        f.write_all(&bytes)?;
        f.flush()
    }
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let n = dot(v, v).sqrt();
    if n > 0.0 {
        [v[0] / n, v[1] / n, v[2] / n]
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_follow_the_suffix_as_lammps_reads_it() {
        assert_eq!(ImageFormat::from_name("img.*.jpg"), ImageFormat::Jpeg);
        assert_eq!(ImageFormat::from_name("a.JPEG"), ImageFormat::Jpeg);
        assert_eq!(ImageFormat::from_name("a.png"), ImageFormat::Png);
        assert_eq!(ImageFormat::from_name("a.Png"), ImageFormat::Ppm);
        assert_eq!(ImageFormat::from_name("a.ppm"), ImageFormat::Ppm);
        assert_eq!(ImageFormat::from_name("img"), ImageFormat::Ppm);
        assert_eq!(ImageFormat::from_name(".png"), ImageFormat::Ppm);
    }

    #[test]
    fn the_nearer_sphere_covers_the_farther_one() {
        let mut r = Raster::new(20, 10, [0.0; 3]);
        r.sphere(10.0, 5.0, 4.0, 10.0, 1.0, [1.0, 0.0, 0.0], true);
        r.sphere(12.0, 5.0, 4.0, 5.0, 1.0, [0.0, 1.0, 0.0], true);
        let b = r.rgb_bytes();
        let at = |x: usize, y: usize| {
            let k = ((9 - y) * 20 + x) * 3;
            [b[k], b[k + 1], b[k + 2]]
        };
        assert!(at(11, 5)[1] > at(11, 5)[0], "green in front");
        assert!(at(7, 5)[0] > 2 * at(7, 5)[1], "red beside it");
        assert_eq!(at(0, 0), [0, 0, 0], "background");
        // the PPM header and size
        let ppm = r.encode(ImageFormat::Ppm).unwrap();
        assert!(ppm.starts_with(b"P6\n20 10\n255\n"));
        assert_eq!(ppm.len(), 13 + 20 * 10 * 3);
        let jpg = r.encode(ImageFormat::Jpeg).unwrap();
        assert_eq!(&jpg[..2], &[0xFF, 0xD8]);
    }
}
