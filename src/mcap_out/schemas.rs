//! The JSON Schemas of `run.mcap`'s Foxglove channels, copied unchanged from the
//! official Foxglove schemas: the npm package `@foxglove/schemas` 2.1.0 (MIT,
//! generated from github.com/foxglove/foxglove-sdk, `typescript/schemas`; the
//! successor of github.com/foxglove/schemas' `schemas/jsonschema/*.json`), its
//! `dist/jsonschema` exports `FrameTransforms` and `SceneUpdate` written out with
//! `JSON.stringify(schema, null, 2)`. The files beside this one, `foxglove/*.json`,
//! are those texts byte for byte. Foxglove and Lichtblick recognise the messages by
//! the schema names; the texts say what every field is.
//!
//! The schema of `/signals` is made per run from its columns (`super::signals`).

/// The MCAP schema encoding of every channel: JSON Schema.
pub const ENCODING: &str = "jsonschema";

/// The MCAP message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";

/// Name of the schema of `/tf`.
pub const FRAME_TRANSFORMS_NAME: &str = "foxglove.FrameTransforms";

/// `foxglove.FrameTransforms`: a batch of transforms between frames.
pub const FRAME_TRANSFORMS: &str = include_str!("foxglove/FrameTransforms.json");

/// Name of the schema of `/scene` and `/scene/robot`.
pub const SCENE_UPDATE_NAME: &str = "foxglove.SceneUpdate";

/// `foxglove.SceneUpdate`: entities to add to or delete from a 3D scene.
pub const SCENE_UPDATE: &str = include_str!("foxglove/SceneUpdate.json");

/// `foxglove.SceneEntityDeletionType.ALL`: delete every earlier entity of the topic.
pub const DELETE_ALL: u8 = 1;

/// `foxglove.LineType.LINE_LOOP`: a closed polygon.
pub const LINE_LOOP: u8 = 1;

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> serde_json::Value {
        serde_json::from_str(text).expect("schema is JSON")
    }

    #[test]
    fn schemas_parse_and_are_named_as_their_channels_say() {
        for (name, text) in [
            (FRAME_TRANSFORMS_NAME, FRAME_TRANSFORMS),
            (SCENE_UPDATE_NAME, SCENE_UPDATE),
        ] {
            let s = parse(text);
            assert_eq!(s["title"], name);
            assert_eq!(s["type"], "object");
        }
    }

    /// The constants are the schema's own.
    #[test]
    fn enum_constants_match_the_schema() {
        let s = parse(SCENE_UPDATE);
        let del = &s["properties"]["deletions"]["items"]["properties"]["type"]["oneOf"];
        assert_eq!(del[usize::from(DELETE_ALL)]["title"], "ALL");
        assert_eq!(del[usize::from(DELETE_ALL)]["const"], DELETE_ALL);
        let entity = &s["properties"]["entities"]["items"]["properties"];
        let line = &entity["lines"]["items"]["properties"]["type"]["oneOf"];
        assert_eq!(line[usize::from(LINE_LOOP)]["title"], "LINE_LOOP");
        assert_eq!(line[usize::from(LINE_LOOP)]["const"], LINE_LOOP);
    }
}
