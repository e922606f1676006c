//! A polygon's vertex list as a scene writes it: `[[x, y], ..]`, lists like every other vector
//! of a scene file. RON reads a Rust `[f64; 2]` only as a tuple `(x, y)`; both forms are read
//! here, and the list form is written, so a saved scene reads as the docs show it.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::ser::{SerializeSeq, Serializer};

pub fn serialize<S: Serializer>(vertices: &[[f64; 2]], s: S) -> Result<S::Ok, S::Error> {
    let mut seq = s.serialize_seq(Some(vertices.len()))?;
    for v in vertices {
        seq.serialize_element(&v[..])?;
    }
    seq.end()
}

pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    d.deserialize_seq(ListOf)
}

/// The outer list.
struct ListOf;

impl<'de> Visitor<'de> for ListOf {
    type Value = Vec<[f64; 2]>;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a list of vertices, [[x, y], ..]")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut out = Vec::new();
        while let Some(Vertex(v)) = seq.next_element()? {
            out.push(v);
        }
        Ok(out)
    }
}

/// One vertex, `[x, y]` or `(x, y)`.
struct Vertex([f64; 2]);

impl<'de> de::Deserialize<'de> for Vertex {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(Pair).map(Vertex)
    }
}

struct Pair;

impl<'de> Visitor<'de> for Pair {
    type Value = [f64; 2];

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a vertex [x, y]")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let x = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(0, &self))?;
        let y = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(1, &self))?;
        if seq.next_element::<f64>()?.is_some() {
            return Err(de::Error::invalid_length(3, &self));
        }
        Ok([x, y])
    }
}

#[cfg(test)]
mod tests {
    //! Contract: a polygon reads from the list form the docs show and from RON's tuple form,
    //! is written back in the list form, and survives a `--set` override (JSON) unchanged.
    use crate::scene::{ShapeSpec, apply_override, parse_scene, to_ron};

    fn scene(vertices: &str) -> String {
        format!(
            r#"SceneSpec(dimension: 2, particle_spacing: 0.01, fluid: (density: 1000.0, sound_speed: Some(20.0)),
            tank: Some((min: [0.0, 0.0], max: [1.0, 1.0])),
            fluid_blocks: [(min: [0.0, 0.0], max: [0.2, 0.2])],
            obstacles: [(name: "wedge", shape: Polygon(vertices: {vertices}))],
            end_time: 0.1)"#
        )
    }

    fn vertices(text: &str) -> Vec<[f64; 2]> {
        let s = parse_scene(text, "t.ron".as_ref(), &[]).unwrap_or_else(|e| panic!("{e}"));
        match &s.obstacles[0].shape {
            ShapeSpec::Polygon { vertices } => vertices.clone(),
            other => panic!("{other:?}"),
        }
    }

    /// Broken once: with the plain `Vec<[f64; 2]>` the list form failed with
    /// "Expected opening `(`".
    #[test]
    fn polygon_reads_lists_and_tuples_and_writes_lists() {
        let expect = vec![[0.5, 0.0], [0.7, 0.0], [0.6, 0.1]];
        let lists = scene("[[0.5, 0.0], [0.7, 0.0], [0.6, 0.1]]");
        assert_eq!(vertices(&lists), expect);
        assert_eq!(vertices(&scene("[(0.5, 0.0), (0.7, 0.0), (0.6, 0.1)]")), expect);
        let s = parse_scene(&lists, "t.ron".as_ref(), &[]).unwrap();
        let written = to_ron(&s);
        assert!(written.contains("[0.5, 0.0]") || written.contains("[\n"), "{written}");
        assert!(!written.contains("(0.5, 0.0)"), "{written}");
        assert_eq!(vertices(&written), expect);
        let moved = apply_override(&s, "obstacles.0.name=w").unwrap();
        assert_eq!(moved.obstacles[0].shape, s.obstacles[0].shape);
    }

    #[test]
    fn a_vertex_needs_two_coordinates() {
        let e = parse_scene(&scene("[[0.5, 0.0, 1.0]]"), "t.ron".as_ref(), &[]).unwrap_err();
        assert!(e.to_string().contains("vertex"), "{e}");
    }
}
