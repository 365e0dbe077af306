//! The cells' axis-aligned boxes, for the overlap model.

/// The cells' axis-aligned boxes from their faces, or `None` if some cell is not one: each
/// face `(cell, centre, area vector)` bounds its cell along the axis of its normal (every
/// normal must be within 1e-6 of an axis), and the box's volume must be the cell's to 1e-6.
/// A cell without faces along an axis (a 2-D mesh's empty direction, whose faces the finite
/// volume patches leave out) gets the extent `V / (extent of the other two)` there, centred.
pub fn cell_boxes(
    centres: &[[f64; 3]],
    volumes: &[f64],
    faces: impl Iterator<Item = (usize, [f64; 3], [f64; 3])>,
) -> Option<Vec<[[f64; 3]; 2]>> {
    let n = centres.len();
    let mut boxes = vec![[[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]]; n];
    for (c, x, sf) in faces {
        let mag = (sf[0] * sf[0] + sf[1] * sf[1] + sf[2] * sf[2]).sqrt();
        if mag == 0.0 {
            continue;
        }
        let a = (0..3).find(|&a| sf[a].abs() >= (1.0 - 1e-6) * mag)?;
        let b = boxes.get_mut(c)?;
        b[0][a] = b[0][a].min(x[a]);
        b[1][a] = b[1][a].max(x[a]);
    }
    for ((b, x), &v) in boxes.iter_mut().zip(centres).zip(volumes) {
        let known: Vec<usize> = (0..3).filter(|&a| b[1][a] > b[0][a]).collect();
        if known.len() == 2 {
            let a = (0..3).find(|a| !known.contains(a))?;
            let ext = v / ((b[1][known[0]] - b[0][known[0]]) * (b[1][known[1]] - b[0][known[1]]));
            b[0][a] = x[a] - 0.5 * ext;
            b[1][a] = x[a] + 0.5 * ext;
        } else if known.len() != 3 {
            return None;
        }
        let vol: f64 = (0..3).map(|a| b[1][a] - b[0][a]).product();
        if (vol - v).abs() > 1e-6 * v {
            return None;
        }
    }
    Some(boxes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The faces of one box cell `[lo, hi]` as `cell_boxes` takes them (cell, centre, Sf),
    /// without the faces normal to the axes in `skip` (a 2-D mesh's empty direction).
    fn box_faces(
        c: usize,
        lo: [f64; 3],
        hi: [f64; 3],
        skip: &[usize],
    ) -> Vec<(usize, [f64; 3], [f64; 3])> {
        let mid = [0, 1, 2].map(|a| 0.5 * (lo[a] + hi[a]));
        let mut faces = Vec::new();
        for a in (0..3).filter(|a| !skip.contains(a)) {
            let area: f64 = (0..3).filter(|&b| b != a).map(|b| hi[b] - lo[b]).product();
            for (x, sign) in [(lo[a], -1.0), (hi[a], 1.0)] {
                let mut centre = mid;
                centre[a] = x;
                let mut sf = [0.0; 3];
                sf[a] = sign * area;
                faces.push((c, centre, sf));
            }
        }
        faces
    }

    /// Boxes from faces: exact for box cells; the missing extent of a 2-D cell from its
    /// volume; `None` for a tilted face or a volume that is not the box's.
    #[test]
    fn cell_boxes_from_faces() {
        let (lo, hi) = ([0.0, 1.0, 2.0], [0.5, 1.25, 3.0]);
        let v = 0.5 * 0.25;
        let mid = [0.25, 1.125, 2.5];
        let b = cell_boxes(&[mid], &[v], box_faces(0, lo, hi, &[]).into_iter()).unwrap();
        assert_eq!(b, vec![[lo, hi]]);
        let b2 = cell_boxes(&[mid], &[v], box_faces(0, lo, hi, &[2]).into_iter()).unwrap();
        assert!((b2[0][0][2] - 2.0).abs() < 1e-15 && (b2[0][1][2] - 3.0).abs() < 1e-15);
        let mut tilted = box_faces(0, lo, hi, &[]);
        tilted[0].2 = [-0.1, 0.01, 0.0];
        assert_eq!(cell_boxes(&[mid], &[v], tilted.into_iter()), None);
        assert_eq!(
            cell_boxes(&[mid], &[1.1 * v], box_faces(0, lo, hi, &[]).into_iter()),
            None
        );
    }
}
