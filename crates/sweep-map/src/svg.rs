//! An SVG picture of a segmented map: rooms in colours over the map, walls dark,
//! doors as red circles, sector names at their centres.

use crate::grid::Cell;
use crate::world::SegmentedMap;
use std::fmt::Write;

fn colour(label: u16) -> String {
    // Spread hues by the golden angle; light, readable colours.
    let hue = (f64::from(label) * 137.508) % 360.0;
    format!("hsl({hue:.0},65%,72%)")
}

/// The picture as SVG text, one unit per cell (the map's pixels), y down as in the
/// image.
#[must_use]
pub fn to_svg(map: &SegmentedMap) -> String {
    let g = map.grid();
    let (w, h) = (g.width(), g.height());
    let labels = map.labels();
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" height="{h}" shape-rendering="crispEdges">"#
    );
    let _ = writeln!(out, r##"<rect width="{w}" height="{h}" fill="#bdbdbd"/>"##);
    // Runs of equal cells per row.
    for y in 0..h {
        let mut x = 0;
        while x < w {
            let i = y * w + x;
            let key = (g.cells()[i], labels[i]);
            let mut end = x + 1;
            while end < w && (g.cells()[y * w + end], labels[y * w + end]) == key {
                end += 1;
            }
            let fill = match key {
                (Cell::Occupied, _) => Some("#222".to_owned()),
                (Cell::Free, 0) => Some("#fff".to_owned()),
                (Cell::Free, l) => Some(colour(l)),
                (Cell::Unknown, _) => None,
            };
            if let Some(fill) = fill {
                let _ = writeln!(
                    out,
                    r#"<rect x="{x}" y="{y}" width="{}" height="1" fill="{fill}"/>"#,
                    end - x
                );
            }
            x = end;
        }
    }
    let res = g.resolution();
    let to_px = |p: sweep_core::Point2| {
        (
            (p.x - g.origin().x) / res,
            h as f64 - (p.y - g.origin().y) / res,
        )
    };
    for d in map.doors() {
        let (cx, cy) = to_px(d.circle.centre);
        let _ = writeln!(
            out,
            r##"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="none" stroke="#d00" stroke-width="1.5"><title>{}</title></circle>"##,
            d.circle.radius / res,
            d.name
        );
    }
    for s in map.sectors() {
        let (cx, cy) = to_px(s.centre);
        let _ = writeln!(
            out,
            r#"<text x="{cx:.1}" y="{cy:.1}" font-size="14" text-anchor="middle" font-family="sans-serif">{}</text>"#,
            s.name
        );
    }
    out.push_str("</svg>\n");
    out
}
