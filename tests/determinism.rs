//! Same scene + seed → the same bytes, run after run and for one or two threads, for
//! every model in `rta1::illum::MODELS` (new models are covered as they register).

use rta1::scene::Scene;
use rta2::image::{Encoding, ImageSink};
use rta2::store::{encode, Format};

/// The EXR bytes of a render, or why the model refuses the scene.
fn render_bytes(scene: &Scene, model: &str, threads: usize, seed: u64) -> Result<Vec<u8>, String> {
    // Radiosity's solve at its default patch size takes seconds: coarse patches keep
    // this test quick (the solve's own thread invariance is tested in `radiosity`).
    let options = if model == "radiosity" { vec!["patch-size=150".to_owned()] } else { Vec::new() };
    let m = rta::prepared_model(model, &options, scene).map_err(|e| e.to_string())?;
    let settings = rta::render::Settings {
        width: 61,
        height: 35,
        spp: 5,
        max_depth: 6,
        threads: Some(threads),
        seed,
        ..rta::render::Settings::default()
    };
    let mut sink = ImageSink::new();
    if let Err(e) = rta::render::render(scene, m.as_ref(), &settings, &mut sink) {
        panic!("{model}: {e}");
    }
    // EXR keeps the linear f32 values, so equal files mean equal bits.
    Ok(encode(&sink, Format::Exr, Encoding::Srgb).unwrap_or_default())
}

#[test]
fn every_model_gives_the_same_bytes_across_runs_and_thread_counts() {
    let scenes: Vec<Scene> = ["default.rta", "sparc.rta", "pcrt.rta", "cornell-area.toml"]
        .iter()
        .map(|n| {
            rta::scene::load(Some(&crate::support::root().join("scenes").join(n)))
                .unwrap_or_default()
        })
        .collect();
    assert!(scenes.iter().all(|s| !s.objects.is_empty()), "the scenes load");
    for model in rta1::illum::names() {
        let mut rendered = 0;
        for (k, scene) in scenes.iter().enumerate() {
            let one = match render_bytes(scene, model, 1, 7) {
                Ok(bytes) => bytes,
                Err(why) => {
                    // Only radiosity refuses scenes (those with quadrics or a floor).
                    println!("{model:<12} scene {k}: refused: {why}");
                    assert_eq!(model, "radiosity", "{model}, scene {k}: {why}");
                    continue;
                }
            };
            let again = render_bytes(scene, model, 1, 7).unwrap_or_default();
            let two = render_bytes(scene, model, 2, 7).unwrap_or_default();
            let other_seed = render_bytes(scene, model, 2, 8).unwrap_or_default();
            println!("{model:<12} scene {k}: {} bytes; 1 vs 1 thread equal {}, 1 vs 2 threads equal {}, seed 7 vs 8 differ {}", one.len(), one == again, one == two, one != other_seed);
            assert!(!one.is_empty());
            assert!(one == again, "{model}, scene {k}: two runs differ");
            assert!(one == two, "{model}, scene {k}: 1 and 2 threads differ");
            // Jittered samples (spp 5) must depend on the seed, or the check above is empty.
            assert!(one != other_seed, "{model}, scene {k}: the seed changes nothing");
            rendered += 1;
        }
        assert!(rendered > 0, "{model} rendered none of the scenes");
    }
}
