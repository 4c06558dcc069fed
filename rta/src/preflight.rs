//! Checks a render makes before its work, cheapest first: what the flags alone decide
//! is checked before the scene is read (the output's path and format,
//! [`crate::output::image_format`]; `--model`, an image size given by flags against
//! `--max-pixels`, the checkpoint's path), and the checkpoint is checked against every
//! file the scene read once it is loaded.

use crate::cli::RenderArgs;
use crate::scene::Inputs;
use crate::Error;
use rta2::store::Format;

/// What the flags alone decide: the output format, and refusals that need no scene.
pub fn before_scene(args: &RenderArgs) -> Result<Format, Error> {
    let format = crate::output::image_format(args)?;
    if let Some(m) = &args.model {
        rta1::illum::create(m).map_err(|e| Error::Input(e.to_string()))?;
    }
    if args.denoise && !crate::denoise::AVAILABLE {
        return Err(Error::Input(crate::denoise::REFUSAL.to_owned()));
    }
    if args.denoise && args.screen != "truecolor" {
        return Err(Error::Input(format!(
            "--denoise and --screen {} do not go together: the palette is made from the image before it is denoised",
            args.screen
        )));
    }
    if let Some(list) = &args.aov {
        crate::aov::parse(list)?;
        if format != Format::Exr {
            return Err(Error::Input(format!(
                "--aov: the layers are stored in a multi-layer .exr; {} is not one (give -o FILE.exr)",
                args.output.display()
            )));
        }
        if args.exposure != 0.0 {
            return Err(Error::Input(
                "--aov and --exposure do not go together: the lighting layers sum to the unexposed image".to_owned(),
            ));
        }
    }
    if let (Some(w), Some(h)) = (args.width, args.height) {
        check_pixels(w, h, args.limits.max_pixels)?;
    }
    if let Some(ckpt) = &args.checkpoint {
        let refuse = |what: &str| {
            Error::Input(format!(
                "--checkpoint {}: it is the {what}; a checkpoint needs a file of its own",
                ckpt.display()
            ))
        };
        if crate::checkpoint::same_file(ckpt, &args.output) {
            return Err(refuse("output image (-o)"));
        }
        if args.scene.as_deref().is_some_and(|s| crate::checkpoint::same_file(ckpt, s)) {
            return Err(refuse("scene file"));
        }
        if !args.resume && std::fs::symlink_metadata(ckpt).is_ok() {
            return Err(Error::Input(format!(
                "--checkpoint {0}: the file exists; add --resume or remove {0}",
                ckpt.display()
            )));
        }
    }
    Ok(format)
}

/// The checkpoint is none of the files the scene read.
pub fn after_scene(args: &RenderArgs, inputs: &Inputs) -> Result<(), Error> {
    if let Some(ckpt) = &args.checkpoint {
        if let Some(f) = inputs.files.iter().find(|f| crate::checkpoint::same_file(ckpt, f)) {
            return Err(Error::Input(format!(
                "--checkpoint {}: it is {}, which the scene reads; a checkpoint needs a file of its own",
                ckpt.display(),
                f.display()
            )));
        }
    }
    Ok(())
}

/// `width × height` against `--max-pixels`.
pub fn check_pixels(width: u32, height: u32, max: u64) -> Result<(), Error> {
    let pixels = u64::from(width) * u64::from(height);
    if pixels > max {
        return Err(Error::Input(format!(
            "an image of {width} × {height} = {pixels} pixels is over the limit of {max} pixels (raise it with --max-pixels)"
        )));
    }
    Ok(())
}
