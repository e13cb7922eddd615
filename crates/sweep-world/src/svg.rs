//! SVG pictures of a world: sectors labelled, doors shaded by their probability of
//! being open, furniture drawn dark or light by reflectivity, walls.
//!
//! [`SvgCanvas`] maps world meters (y up) to picture pixels (y down); other crates draw
//! trajectories and coverage on top of [`SvgCanvas::draw_world`].

use crate::world::{FurnitureShape, World};
use core::fmt::Write as _;
use sweep_core::{DoorState, Point2, Real, Rect, Surface};

/// How a picture is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Pixels per meter.
    pub scale: Real,
    /// Blank border around the world (in pixels).
    pub margin: Real,
    /// Whether to write sector and door names.
    pub labels: bool,
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self {
            scale: 60.0,
            margin: 20.0,
            labels: true,
        }
    }
}

/// An SVG picture in progress over a world rectangle.
///
/// # Examples
///
/// ```
/// use sweep_core::Point2;
/// use sweep_world::{SvgCanvas, SvgOptions, World};
///
/// let office = World::paper_office();
/// let mut canvas = SvgCanvas::new(office.bounds(), SvgOptions::default());
/// canvas.draw_world(&office);
/// canvas.polyline(&[Point2::new(1.0, 1.0), Point2::new(2.0, 3.0)], "#1f77b4", 2.0);
/// let svg = canvas.finish();
/// assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
/// ```
#[derive(Debug, Clone)]
pub struct SvgCanvas {
    bounds: Rect,
    options: SvgOptions,
    body: String,
}

/// Escapes text for an SVG text node or attribute.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Red (closed) to green (open) for a probability in [0, 1].
fn probability_colour(p: Real) -> String {
    let p = p.clamp(0.0, 1.0);
    let r = (220.0 * (1.0 - p) + 30.0 * p) as u8;
    let g = (40.0 * (1.0 - p) + 170.0 * p) as u8;
    let b = (40.0 * (1.0 - p) + 60.0 * p) as u8;
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// A grey for a reflectivity: black for 0, light grey for 1.
fn reflectivity_grey(reflectivity: Real) -> String {
    let v = (20.0 + 200.0 * reflectivity.clamp(0.0, 1.0)) as u8;
    format!("#{v:02x}{v:02x}{v:02x}")
}

impl SvgCanvas {
    /// A blank picture of the world rectangle `bounds`.
    #[must_use]
    pub fn new(bounds: Rect, options: SvgOptions) -> Self {
        Self {
            bounds,
            options,
            body: String::new(),
        }
    }

    /// The pixel position of a world point.
    #[must_use]
    pub fn to_pixels(&self, p: Point2) -> (Real, Real) {
        let o = &self.options;
        (
            o.margin + (p.x - self.bounds.min.x) * o.scale,
            o.margin + (self.bounds.max.y - p.y) * o.scale,
        )
    }

    /// The picture's width and height (in pixels).
    #[must_use]
    pub fn size(&self) -> (Real, Real) {
        let o = &self.options;
        (
            self.bounds.width() * o.scale + 2.0 * o.margin,
            self.bounds.height() * o.scale + 2.0 * o.margin,
        )
    }

    /// Pixels per meter.
    #[must_use]
    pub fn scale(&self) -> Real {
        self.options.scale
    }

    /// Appends raw SVG elements (in pixel coordinates).
    pub fn raw(&mut self, element: &str) {
        self.body.push_str(element);
        self.body.push('\n');
    }

    /// A filled axis-aligned rectangle in world coordinates.
    pub fn rect(&mut self, r: &Rect, fill: &str, opacity: Real) {
        let (x, y) = self.to_pixels(r.top_left());
        let s = self.options.scale;
        let _ = writeln!(
            self.body,
            r#"<rect x="{x:.2}" y="{y:.2}" width="{:.2}" height="{:.2}" fill="{fill}" fill-opacity="{opacity:.3}"/>"#,
            r.width() * s,
            r.height() * s
        );
    }

    /// A circle in world coordinates.
    pub fn circle(&mut self, centre: Point2, radius: Real, fill: &str, stroke: &str) {
        let (x, y) = self.to_pixels(centre);
        let _ = writeln!(
            self.body,
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" fill="{fill}" stroke="{stroke}"/>"#,
            radius * self.options.scale
        );
    }

    /// A polyline through world points, `width` pixels wide.
    pub fn polyline(&mut self, points: &[Point2], colour: &str, width: Real) {
        if points.is_empty() {
            return;
        }
        let mut d = String::with_capacity(points.len() * 16);
        for p in points {
            let (x, y) = self.to_pixels(*p);
            let _ = write!(d, "{x:.2},{y:.2} ");
        }
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{width}" stroke-linejoin="round"/>"#,
            d.trim_end()
        );
    }

    /// Text centred on a world point.
    pub fn text(&mut self, at: Point2, text: &str, size: Real, colour: &str) {
        let (x, y) = self.to_pixels(at);
        let _ = writeln!(
            self.body,
            r#"<text x="{x:.2}" y="{y:.2}" font-family="sans-serif" font-size="{size:.1}" fill="{colour}" text-anchor="middle" dominant-baseline="middle">{}</text>"#,
            escape(text)
        );
    }

    /// Draws the world: sectors (corridor parts lighter), furniture by reflectivity,
    /// walls, door circles shaded from red (o = 0) to green (o = 1), and names.
    pub fn draw_world(&mut self, world: &World) {
        let linked: Vec<bool> = {
            let mut v = vec![false; world.sectors().len()];
            for [a, b] in world.links() {
                v[a.index()] = true;
                v[b.index()] = true;
            }
            v
        };
        for (s, corridor) in world.sectors().iter().zip(&linked) {
            let fill = if *corridor { "#fbf7ec" } else { "#eef3f8" };
            self.rect(&s.rect, fill, 1.0);
        }
        for f in world.furniture() {
            let fill = reflectivity_grey(f.reflectivity);
            match &f.shape {
                FurnitureShape::Rectangle(r) => self.rect(r, &fill, 1.0),
                FurnitureShape::Circle(c) => self.circle(c.centre, c.radius, &fill, "#555"),
                FurnitureShape::ConvexPolygon(points) => {
                    let mut d = String::new();
                    for p in points {
                        let (x, y) = self.to_pixels(*p);
                        let _ = write!(d, "{x:.2},{y:.2} ");
                    }
                    let _ = writeln!(
                        self.body,
                        r##"<polygon points="{}" fill="{fill}" stroke="#555"/>"##,
                        d.trim_end()
                    );
                }
            }
        }
        // 8 cm walls in a building, thinner in a small arena (2 % of its short side).
        let short_side = self.bounds.width().min(self.bounds.height());
        let wall_width = (0.08_f64.min(0.02 * short_side) * self.options.scale).max(1.5);
        for w in world.walls() {
            let colour = match w.surface {
                Surface::ClosedDoor(_) => "#b22222",
                _ => "#222",
            };
            self.polyline(&[w.a, w.b], colour, wall_width);
        }
        let label_size = (0.3 * self.options.scale).max(8.0);
        for d in world.doors() {
            let p = d.effective_open_probability();
            let fill = probability_colour(p);
            let stroke = if d.state == DoorState::Closed {
                "#b22222"
            } else {
                "#333"
            };
            let (x, y) = self.to_pixels(d.circle.centre);
            let _ = writeln!(
                self.body,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.2}" fill="{fill}" fill-opacity="0.55" stroke="{stroke}"><title>{} o={p:.2}</title></circle>"#,
                d.circle.radius * self.options.scale,
                escape(&d.name)
            );
            if self.options.labels {
                self.text(d.circle.centre, &d.name, 0.6 * label_size, "#111");
            }
        }
        if self.options.labels {
            for s in world.sectors() {
                let at = Point2::new(s.centre.x, s.centre.y);
                self.text(at, &s.name, label_size, "#345");
            }
        }
    }

    /// The finished SVG document.
    #[must_use]
    pub fn finish(self) -> String {
        let (w, h) = self.size();
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.2} {h:.2}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
            self.body
        )
    }
}

impl World {
    /// The world as an SVG picture with the default options.
    ///
    /// # Examples
    ///
    /// ```
    /// let svg = sweep_world::World::paper_office().to_svg();
    /// assert!(svg.contains(">S1</text>") && svg.contains("D3,6"));
    /// ```
    #[must_use]
    pub fn to_svg(&self) -> String {
        self.to_svg_with(SvgOptions::default())
    }

    /// The world as an SVG picture.
    #[must_use]
    pub fn to_svg_with(&self, options: SvgOptions) -> String {
        let mut canvas = SvgCanvas::new(self.bounds(), options);
        canvas.draw_world(self);
        canvas.finish()
    }
}
