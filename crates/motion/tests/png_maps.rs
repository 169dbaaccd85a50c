//! PNG occupancy maps: the shipped PGM map re-encoded as PNG (8-bit grey,
//! 16-bit grey, 8-bit RGB with equal channels, by the `png` crate's
//! encoder) decodes to the same grey levels, a scenario pointing at the PNG
//! loads the same world and plans the same path, and a damaged PNG is a
//! typed map error naming the file.

use hitch_motion::Options;
use hitch_motion::car::plan_scenario as plan;
use hitch_world::bitmap::Pgm;
use hitch_world::{Error, Scenario};

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn encode(pgm: &Pgm, color: png::ColorType, depth: png::BitDepth) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, pgm.width as u32, pgm.height as u32);
        enc.set_color(color);
        enc.set_depth(depth);
        let mut w = enc.write_header().expect("header");
        let data: Vec<u8> = pgm
            .pixels
            .iter()
            .flat_map(|&v| {
                let v8 = (u32::from(v) * 255 / u32::from(pgm.maxval)) as u8;
                match (color, depth) {
                    (png::ColorType::Rgb, _) => vec![v8, v8, v8],
                    (_, png::BitDepth::Sixteen) => (u16::from(v8) * 257).to_be_bytes().to_vec(),
                    _ => vec![v8],
                }
            })
            .collect();
        w.write_image_data(&data).expect("data");
    }
    out
}

#[test]
fn png_maps_decode_like_the_pgm_and_plan_the_same() {
    let pgm_bytes = std::fs::read(root().join("maps/warehouse.pgm")).expect("shipped map");
    let pgm = Pgm::parse(&pgm_bytes, "warehouse.pgm").expect("valid PGM");
    assert_eq!(pgm.maxval, 255, "the shipped map is 8-bit");
    let dir = std::env::temp_dir().join(format!("hitch-png-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("maps")).expect("temp dir");
    let text = std::fs::read_to_string(root().join("warehouse.toml")).expect("scenario");
    let reference = Scenario::from_file(root().join("warehouse.toml")).expect("loads");
    let want = plan(&reference, &Options::default()).expect("plans");
    for (color, depth) in [
        (png::ColorType::Grayscale, png::BitDepth::Eight),
        (png::ColorType::Grayscale, png::BitDepth::Sixteen),
        (png::ColorType::Rgb, png::BitDepth::Eight),
    ] {
        let bytes = encode(&pgm, color, depth);
        let back = Pgm::decode(&bytes, "map.png").expect("decodes");
        assert_eq!((back.width, back.height), (pgm.width, pgm.height));
        let scale = u32::from(back.maxval) / 255;
        for (a, b) in back.pixels.iter().zip(&pgm.pixels) {
            assert_eq!(u32::from(*a), u32::from(*b) * scale, "{color:?} {depth:?}");
        }
        std::fs::write(dir.join("maps/warehouse.png"), &bytes).expect("write");
        let toml = text.replace("maps/warehouse.pgm", "maps/warehouse.png");
        std::fs::write(dir.join("warehouse.toml"), &toml).expect("write");
        let sc = Scenario::from_file(dir.join("warehouse.toml")).expect("PNG scenario loads");
        assert_eq!(
            sc.world.obstacles().len(),
            reference.world.obstacles().len()
        );
        for k in 0..400 {
            let (x, y) = (0.05 * k as f64, 15.0 * ((k * 37 % 400) as f64 / 400.0));
            assert_eq!(sc.world.occupied(x, y), reference.world.occupied(x, y));
        }
        let got = plan(&sc, &Options::default()).expect("plans");
        assert!((got.length - want.length).abs() < 1e-12);
    }
    // A damaged PNG: a typed map error naming the file.
    let mut bytes = encode(&pgm, png::ColorType::Grayscale, png::BitDepth::Eight);
    bytes.truncate(60);
    std::fs::write(dir.join("maps/warehouse.png"), &bytes).expect("write");
    match Scenario::from_file(dir.join("warehouse.toml")) {
        Err(Error::Pgm { path, .. }) => assert!(path.ends_with("warehouse.png"), "{path}"),
        other => panic!("expected a map error, got {other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}
