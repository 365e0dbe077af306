//! Particle output for ParaView: one VTK XML PolyData file (`.vtp`, ascii) per CFD write
//! time and a `.pvd` collection indexing them. The layout in a case (beside OpenFOAM's
//! time directories, which keep the fields, eps_f included, for `case.foam`):
//!
//! ```text
//! <case>/VTK/particles.pvd                          index of all written times
//! <case>/VTK/particles/particles_<timeIndex>.vtp    the particles at one write time
//! ```
//!
//! foamToVTK writes `VTK/<caseName>_<timeIndex>.vtm`, `VTK/<caseName>_<timeIndex>/`,
//! `VTK/lagrangian/` and `VTK/<caseName>.vtm.series`, so the names do not clash (but
//! `foamToVTK -overwrite` removes the whole `VTK/` folder).
//!
//! Each `.vtp` holds the particle centres as points (one vertex cell each, so that ParaView
//! draws them in any representation) with the point data `id` (Int32), `radius`,
//! `velocity` (3), `fluidForce` (3) and `voidfraction` (eps_f at the particle), all
//! Float64 written in the shortest form that reads back to the same double. Every file
//! is written to a temporary name and renamed, so a killed run leaves complete files and
//! a valid index.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::io;
use std::path::{Path, PathBuf};

/// The particles of one write time (borrowed, one entry per particle in each slice).
#[derive(Debug, Clone, Copy)]
pub struct ParticleFrame<'a> {
    /// LIGGGHTS atom ids.
    pub id: &'a [i32],
    /// Centres, m.
    pub position: &'a [[f64; 3]],
    /// Radii, m.
    pub radius: &'a [f64],
    /// Velocities, m/s.
    pub velocity: &'a [[f64; 3]],
    /// Total fluid force on the particle (drag and the other fluid forces), N.
    pub fluid_force: &'a [[f64; 3]],
    /// Fluid volume fraction eps_f at the particle.
    pub voidfraction: &'a [f64],
}

impl ParticleFrame<'_> {
    /// Number of particles; an error if the slices differ in length.
    pub fn len(&self) -> io::Result<usize> {
        let n = self.id.len();
        let lens = [
            ("position", self.position.len()),
            ("radius", self.radius.len()),
            ("velocity", self.velocity.len()),
            ("fluidForce", self.fluid_force.len()),
            ("voidfraction", self.voidfraction.len()),
        ];
        match lens.iter().find(|(_, l)| *l != n) {
            Some((name, l)) => Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("particle frame: {n} ids but {l} values of {name}"),
            )),
            None => Ok(n),
        }
    }

    /// Whether the frame has no particles.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// One DataArray of values (text already formatted), a few tuples a line.
fn data_array(out: &mut String, ty: &str, name: &str, ncomp: usize, values: &[String]) {
    let comps = if ncomp > 1 {
        format!(" NumberOfComponents=\"{ncomp}\"")
    } else {
        String::new()
    };
    let _ = writeln!(
        out,
        "        <DataArray type=\"{ty}\" Name=\"{name}\"{comps} format=\"ascii\">"
    );
    let per_line = if ncomp > 1 { 3 * ncomp } else { 6 };
    for chunk in values.chunks(per_line) {
        let _ = writeln!(out, "          {}", chunk.join(" "));
    }
    let _ = writeln!(out, "        </DataArray>");
}

fn floats(v: &[f64]) -> Vec<String> {
    v.iter().map(|x| format!("{x:e}")).collect()
}

fn vectors(v: &[[f64; 3]]) -> Vec<String> {
    v.iter().flatten().map(|x| format!("{x:e}")).collect()
}

/// The VTK XML PolyData text of a frame.
pub fn vtp_string(frame: &ParticleFrame<'_>) -> io::Result<String> {
    let n = frame.len()?;
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str("<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    s.push_str("  <PolyData>\n");
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    s.push_str("      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
    let ids: Vec<String> = frame.id.iter().map(|i| i.to_string()).collect();
    data_array(&mut s, "Int32", "id", 1, &ids);
    data_array(&mut s, "Float64", "radius", 1, &floats(frame.radius));
    data_array(&mut s, "Float64", "velocity", 3, &vectors(frame.velocity));
    data_array(
        &mut s,
        "Float64",
        "fluidForce",
        3,
        &vectors(frame.fluid_force),
    );
    data_array(
        &mut s,
        "Float64",
        "voidfraction",
        1,
        &floats(frame.voidfraction),
    );
    s.push_str("      </PointData>\n");
    s.push_str("      <Points>\n");
    data_array(&mut s, "Float64", "Points", 3, &vectors(frame.position));
    s.push_str("      </Points>\n");
    s.push_str("      <Verts>\n");
    let conn: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    let offsets: Vec<String> = (1..=n).map(|i| i.to_string()).collect();
    data_array(&mut s, "Int64", "connectivity", 1, &conn);
    data_array(&mut s, "Int64", "offsets", 1, &offsets);
    s.push_str("      </Verts>\n");
    s.push_str("    </Piece>\n");
    s.push_str("  </PolyData>\n");
    s.push_str("</VTKFile>\n");
    Ok(s)
}

/// Write a frame as an ascii `.vtp` file (through a temporary file and a rename).
pub fn write_vtp(path: &Path, frame: &ParticleFrame<'_>) -> io::Result<()> {
    crate::atomic::write_text(path, &vtp_string(frame)?)
}

/// The XML reader of the files written here (quick-xml underneath): elements with their
/// attributes, text, the `<?xml ?>` declaration and comments; mismatched or unclosed tags,
/// bad attributes and text outside the root element are errors.
pub mod xml {
    use quick_xml::events::{BytesStart, Event};
    use quick_xml::Reader;
    use std::collections::HashMap;
    use std::io;

    /// An element: name, attributes, child elements and its text (outside the children).
    #[derive(Debug, Clone, Default)]
    pub struct Element {
        /// Tag name.
        pub name: String,
        /// Attributes (unescaped values).
        pub attrs: HashMap<String, String>,
        /// Child elements in order.
        pub children: Vec<Element>,
        /// Text content (unescaped; the pieces between children joined by a space).
        pub text: String,
    }

    impl Element {
        /// The first child of this name.
        pub fn child(&self, name: &str) -> Option<&Element> {
            self.children.iter().find(|c| c.name == name)
        }

        /// All descendants (depth first) of this name.
        pub fn find_all<'a>(&'a self, name: &str, out: &mut Vec<&'a Element>) {
            for c in &self.children {
                if c.name == name {
                    out.push(c);
                }
                c.find_all(name, out);
            }
        }
    }

    fn bad(msg: impl Into<String>) -> io::Error {
        io::Error::new(io::ErrorKind::InvalidData, msg.into())
    }

    /// The element of a start (or empty) tag, its attributes unescaped; a duplicate or
    /// unquoted attribute is an error.
    fn element(tag: &BytesStart<'_>) -> io::Result<Element> {
        let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
        let mut attrs = HashMap::new();
        for a in tag.attributes() {
            let a = a.map_err(|e| bad(format!("bad attribute in <{name}>: {e}")))?;
            let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
            let value = a
                .unescape_value()
                .map_err(|e| bad(format!("attribute `{key}` in <{name}>: {e}")))?
                .into_owned();
            attrs.insert(key, value);
        }
        Ok(Element {
            name,
            attrs,
            ..Default::default()
        })
    }

    /// Parse a document into its root element.
    pub fn parse(text: &str) -> io::Result<Element> {
        let mut reader = Reader::from_str(text);
        let mut stack: Vec<Element> = vec![Element::default()];
        loop {
            let event = reader
                .read_event()
                .map_err(|e| bad(format!("XML at byte {}: {e}", reader.error_position())))?;
            match event {
                Event::Start(tag) => stack.push(element(&tag)?),
                Event::Empty(tag) => {
                    let el = element(&tag)?;
                    stack.last_mut().expect("stack").children.push(el);
                }
                Event::End(tag) => {
                    let el = stack.pop().expect("stack");
                    if stack.is_empty() {
                        let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
                        return Err(bad(format!("</{name}> closes no element")));
                    }
                    stack.last_mut().expect("stack").children.push(el);
                }
                Event::Text(t) => {
                    let t = t.unescape().map_err(|e| bad(format!("XML text: {e}")))?;
                    append_text(stack.last_mut().expect("stack"), &t)?;
                }
                Event::CData(t) => {
                    let t = String::from_utf8_lossy(&t).into_owned();
                    append_text(stack.last_mut().expect("stack"), &t)?;
                }
                Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
                Event::Eof => break,
            }
        }
        if stack.len() != 1 {
            return Err(bad(format!(
                "<{}> is not closed",
                stack.last().expect("stack").name
            )));
        }
        let mut doc = stack.pop().expect("stack");
        if doc.children.len() != 1 {
            return Err(bad(format!(
                "{} root elements (one expected)",
                doc.children.len()
            )));
        }
        Ok(doc.children.pop().expect("one root"))
    }

    fn append_text(el: &mut Element, t: &str) -> io::Result<()> {
        let t = t.trim();
        if t.is_empty() {
            return Ok(());
        }
        if el.name.is_empty() {
            return Err(bad("text outside the root element"));
        }
        if !el.text.is_empty() {
            el.text.push(' ');
        }
        el.text.push_str(t);
        Ok(())
    }
}

/// A DataArray read back from a `.vtp` file.
#[derive(Debug, Clone)]
pub struct VtpArray {
    /// VTK type (Int32, Float64, ...).
    pub ty: String,
    /// NumberOfComponents (1 when absent).
    pub components: usize,
    /// The values, all components of the first tuple first.
    pub values: Vec<f64>,
}

/// An ascii `.vtp` file read back: the number of points, the points and the point data.
#[derive(Debug, Clone)]
pub struct VtpData {
    /// NumberOfPoints of the piece.
    pub number_of_points: usize,
    /// The Points array.
    pub points: VtpArray,
    /// Point data arrays by name.
    pub point_data: HashMap<String, VtpArray>,
}

fn read_array(el: &xml::Element) -> io::Result<VtpArray> {
    let bad = |m: String| io::Error::new(io::ErrorKind::InvalidData, m);
    let name = el.attrs.get("Name").cloned().unwrap_or_default();
    if el.attrs.get("format").map(String::as_str) != Some("ascii") {
        return Err(bad(format!("DataArray {name}: not ascii")));
    }
    let components = match el.attrs.get("NumberOfComponents") {
        Some(c) => c
            .parse()
            .map_err(|_| bad(format!("DataArray {name}: NumberOfComponents `{c}`")))?,
        None => 1,
    };
    let values = el
        .text
        .split_whitespace()
        .map(|v| {
            v.parse::<f64>()
                .map_err(|_| bad(format!("DataArray {name}: value `{v}`")))
        })
        .collect::<io::Result<Vec<f64>>>()?;
    Ok(VtpArray {
        ty: el.attrs.get("type").cloned().unwrap_or_default(),
        components,
        values,
    })
}

/// Read an ascii `.vtp` file of one piece (as written by [`write_vtp`]); checks that it is
/// well-formed XML and that every point array holds NumberOfPoints tuples.
pub fn read_vtp(path: &Path) -> io::Result<VtpData> {
    let text = std::fs::read_to_string(path)?;
    let root = xml::parse(&text)?;
    let bad = |m: &str| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("{}: {m}", path.display()),
        )
    };
    if root.name != "VTKFile" || root.attrs.get("type").map(String::as_str) != Some("PolyData") {
        return Err(bad("not a VTKFile of type PolyData"));
    }
    let piece = root
        .child("PolyData")
        .and_then(|p| p.child("Piece"))
        .ok_or_else(|| bad("no PolyData/Piece"))?;
    let n: usize = piece
        .attrs
        .get("NumberOfPoints")
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| bad("no NumberOfPoints"))?;
    let points = piece
        .child("Points")
        .and_then(|p| p.child("DataArray"))
        .ok_or_else(|| bad("no Points"))?;
    let points = read_array(points)?;
    let mut point_data = HashMap::new();
    if let Some(pd) = piece.child("PointData") {
        for a in pd.children.iter().filter(|c| c.name == "DataArray") {
            let name = a.attrs.get("Name").cloned().unwrap_or_default();
            point_data.insert(name, read_array(a)?);
        }
    }
    for (name, a) in
        std::iter::once(("Points", &points)).chain(point_data.iter().map(|(k, v)| (k.as_str(), v)))
    {
        if a.values.len() != n * a.components {
            return Err(bad(&format!(
                "{name}: {} values for {n} points of {} components",
                a.values.len(),
                a.components
            )));
        }
    }
    Ok(VtpData {
        number_of_points: n,
        points,
        point_data,
    })
}

/// One entry of a `.pvd` collection.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    /// The time as written in the `timestep` attribute (OpenFOAM's time name).
    pub timestep: String,
    /// The time value (the `timestep` attribute parsed).
    pub time: f64,
    /// The data file, relative to the `.pvd` file's folder.
    pub file: String,
}

/// A `.pvd` collection (ParaView's time series index), kept sorted by time and rewritten
/// whole, atomically, by [`PvdIndex::write`].
#[derive(Debug, Clone)]
pub struct PvdIndex {
    path: PathBuf,
    entries: Vec<PvdEntry>,
}

impl PvdIndex {
    /// An empty index to be written at `path`.
    pub fn new(path: impl Into<PathBuf>) -> PvdIndex {
        PvdIndex {
            path: path.into(),
            entries: Vec::new(),
        }
    }

    /// The index at `path`: its entries if the file exists, empty if it does not; an error
    /// if it exists but is not a readable collection.
    pub fn open(path: impl Into<PathBuf>) -> io::Result<PvdIndex> {
        let path = path.into();
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(PvdIndex::new(path)),
            Err(e) => return Err(e),
        };
        let bad = |m: String| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{}: {m}", path.display()),
            )
        };
        let root = xml::parse(&text).map_err(|e| bad(e.to_string()))?;
        if root.name != "VTKFile"
            || root.attrs.get("type").map(String::as_str) != Some("Collection")
        {
            return Err(bad("not a VTKFile of type Collection".into()));
        }
        let collection = root
            .child("Collection")
            .ok_or_else(|| bad("no Collection".into()))?;
        let mut entries = Vec::new();
        for d in collection.children.iter().filter(|c| c.name == "DataSet") {
            let timestep = d.attrs.get("timestep").cloned().unwrap_or_default();
            let time = timestep
                .parse::<f64>()
                .map_err(|_| bad(format!("DataSet timestep `{timestep}`")))?;
            let file = d
                .attrs
                .get("file")
                .cloned()
                .ok_or_else(|| bad("DataSet without file".into()))?;
            entries.push(PvdEntry {
                timestep,
                time,
                file,
            });
        }
        let mut index = PvdIndex { path, entries };
        index.sort();
        Ok(index)
    }

    fn sort(&mut self) {
        self.entries.sort_by(|a, b| a.time.total_cmp(&b.time));
    }

    /// Where the index is written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The entries, in time order.
    pub fn entries(&self) -> &[PvdEntry] {
        &self.entries
    }

    /// Drop the entries later than `time + tol` (a run restarted from `time`).
    pub fn keep_until(&mut self, time: f64, tol: f64) {
        self.entries.retain(|e| e.time <= time + tol);
    }

    /// Add an entry; one at the same time (within `tol`) or naming the same file is replaced.
    pub fn insert(&mut self, time: f64, timestep: &str, file: &str, tol: f64) {
        self.entries
            .retain(|e| (e.time - time).abs() > tol && e.file != file);
        self.entries.push(PvdEntry {
            timestep: timestep.to_string(),
            time,
            file: file.to_string(),
        });
        self.sort();
    }

    /// The collection's text.
    pub fn to_xml(&self) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\"?>\n");
        s.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
        s.push_str("  <Collection>\n");
        for e in &self.entries {
            let _ = writeln!(
                s,
                "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>",
                escape(&e.timestep),
                escape(&e.file)
            );
        }
        s.push_str("  </Collection>\n");
        s.push_str("</VTKFile>\n");
        s
    }

    /// Write the index (through a temporary file and a rename).
    pub fn write(&self) -> io::Result<()> {
        crate::atomic::write_text(&self.path, &self.to_xml())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Owned data of a test frame.
    struct Data {
        id: Vec<i32>,
        x: Vec<[f64; 3]>,
        r: Vec<f64>,
        v: Vec<[f64; 3]>,
        f: Vec<[f64; 3]>,
        eps: Vec<f64>,
    }

    fn frame_data() -> Data {
        let n = 5;
        Data {
            id: (0..n).map(|i| 10 + i).collect(),
            x: (0..n)
                .map(|i| [0.1 * i as f64, 1.0 / 3.0, -2.5e-7 * i as f64])
                .collect(),
            r: (0..n).map(|i| 2.5e-3 + 1e-4 * i as f64).collect(),
            v: (0..n).map(|i| [0.0, -1e-300, -0.05 * i as f64]).collect(),
            f: (0..n).map(|i| [1e-9 * i as f64, 0.0, 3.7e-6]).collect(),
            eps: (0..n).map(|i| 1.0 - 0.1 * i as f64).collect(),
        }
    }

    #[test]
    fn vtp_is_well_formed_and_reads_back() {
        let Data {
            id,
            x,
            r,
            v,
            f,
            eps,
        } = frame_data();
        let frame = ParticleFrame {
            id: &id,
            position: &x,
            radius: &r,
            velocity: &v,
            fluid_force: &f,
            voidfraction: &eps,
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.vtp");
        write_vtp(&path, &frame).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        // The generic XML structure: one VTKFile root, PolyData/Piece with five point data
        // arrays, the points and the vertex cells.
        let root = xml::parse(&text).unwrap();
        assert_eq!(root.name, "VTKFile");
        let piece = root.child("PolyData").unwrap().child("Piece").unwrap();
        assert_eq!(piece.attrs["NumberOfPoints"], "5");
        assert_eq!(piece.attrs["NumberOfVerts"], "5");
        let mut arrays = Vec::new();
        root.find_all("DataArray", &mut arrays);
        let summary: Vec<(String, String, usize, usize)> = arrays
            .iter()
            .map(|a| {
                (
                    a.attrs["Name"].clone(),
                    a.attrs["type"].clone(),
                    a.attrs
                        .get("NumberOfComponents")
                        .map_or(1, |c| c.parse().unwrap()),
                    a.text.split_whitespace().count(),
                )
            })
            .collect();
        let expect = [
            ("id", "Int32", 1, 5),
            ("radius", "Float64", 1, 5),
            ("velocity", "Float64", 3, 15),
            ("fluidForce", "Float64", 3, 15),
            ("voidfraction", "Float64", 1, 5),
            ("Points", "Float64", 3, 15),
            ("connectivity", "Int64", 1, 5),
            ("offsets", "Int64", 1, 5),
        ];
        assert_eq!(summary.len(), expect.len());
        for (s, e) in summary.iter().zip(expect) {
            assert_eq!((s.0.as_str(), s.1.as_str(), s.2, s.3), e);
        }
        // Values read back exactly.
        let d = read_vtp(&path).unwrap();
        assert_eq!(d.number_of_points, 5);
        let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
        assert_eq!(d.points.values, flat(&x));
        assert_eq!(d.point_data["velocity"].values, flat(&v));
        assert_eq!(d.point_data["fluidForce"].values, flat(&f));
        assert_eq!(d.point_data["radius"].values, r);
        assert_eq!(d.point_data["voidfraction"].values, eps);
        let ids: Vec<f64> = id.iter().map(|&i| i as f64).collect();
        assert_eq!(d.point_data["id"].values, ids);
        // No temporary file left behind.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn empty_frame_and_mismatched_lengths() {
        let frame = ParticleFrame {
            id: &[],
            position: &[],
            radius: &[],
            velocity: &[],
            fluid_force: &[],
            voidfraction: &[],
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("empty.vtp");
        write_vtp(&path, &frame).unwrap();
        let d = read_vtp(&path).unwrap();
        assert_eq!(d.number_of_points, 0);
        assert_eq!(d.point_data.len(), 5);

        let bad = ParticleFrame {
            id: &[1, 2],
            position: &[[0.0; 3]; 2],
            radius: &[1.0],
            velocity: &[[0.0; 3]; 2],
            fluid_force: &[[0.0; 3]; 2],
            voidfraction: &[1.0; 2],
        };
        let e = write_vtp(&dir.path().join("bad.vtp"), &bad).unwrap_err();
        assert!(e.to_string().contains("radius"), "{e}");
        assert!(!dir.path().join("bad.vtp").exists());
    }

    #[test]
    fn xml_check_rejects_malformed_files() {
        for text in [
            "<a><b></a>",
            "<a>",
            "<a x=1></a>",
            "<a x=\"1\" x=\"2\"/>",
            "<a/><b/>",
            "text<a/>",
            "<a x=\"1></a>",
        ] {
            assert!(xml::parse(text).is_err(), "{text}");
        }
        let ok = xml::parse("<?xml version=\"1.0\"?><!-- c --><a k='v &amp; w'><b/>t</a>").unwrap();
        assert_eq!(ok.attrs["k"], "v & w");
        assert_eq!(ok.text, "t");
        assert_eq!(ok.children.len(), 1);
    }

    #[test]
    fn pvd_rewrite_keeps_earlier_entries_and_restart_drops_later_ones() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("particles.pvd");
        let tol = 1e-4;
        let mut index = PvdIndex::open(&path).unwrap();
        assert!(index.entries().is_empty());
        for (k, name) in ["0.01", "0.02", "0.03", "0.04"].iter().enumerate() {
            let t: f64 = name.parse().unwrap();
            let file = format!("particles/particles_{}.vtp", 50 * (k + 1));
            index.insert(t, name, &file, tol);
            index.write().unwrap();
            // Each rewrite holds all the entries so far, in order.
            let back = PvdIndex::open(&path).unwrap();
            let times: Vec<&str> = back.entries().iter().map(|e| e.timestep.as_str()).collect();
            assert_eq!(times, ["0.01", "0.02", "0.03", "0.04"][..=k]);
            assert_eq!(back.entries().last().unwrap().file, file);
        }
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary files"
        );
        xml::parse(&std::fs::read_to_string(&path).unwrap()).unwrap();

        // Restart from 0.02 (the time value a little off the name): 0.03 and 0.04 go, the
        // new 0.03 is appended.
        let mut index = PvdIndex::open(&path).unwrap();
        index.keep_until(0.020000000000000004, tol);
        assert_eq!(index.entries().len(), 2);
        index.insert(0.03, "0.03", "particles/particles_150.vtp", tol);
        index.write().unwrap();
        let back = PvdIndex::open(&path).unwrap();
        let got: Vec<(&str, &str)> = back
            .entries()
            .iter()
            .map(|e| (e.timestep.as_str(), e.file.as_str()))
            .collect();
        assert_eq!(
            got,
            [
                ("0.01", "particles/particles_50.vtp"),
                ("0.02", "particles/particles_100.vtp"),
                ("0.03", "particles/particles_150.vtp"),
            ]
        );
        // An entry naming the same file as a new one is replaced (time indices restarted).
        let mut index = back;
        index.insert(0.05, "0.05", "particles/particles_50.vtp", tol);
        let files: Vec<&str> = index.entries().iter().map(|e| e.file.as_str()).collect();
        assert_eq!(
            files,
            [
                "particles/particles_100.vtp",
                "particles/particles_150.vtp",
                "particles/particles_50.vtp"
            ]
        );
        // A file that is not a collection is an error.
        std::fs::write(&path, "<VTKFile type=\"PolyData\"></VTKFile>").unwrap();
        assert!(PvdIndex::open(&path).is_err());
    }
}
