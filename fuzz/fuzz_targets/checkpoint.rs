//! Fuzz target: the checkpoint reader behind `--resume`. The first 16 bytes choose the
//! render it is checked against (key, width, height), the rest is the file; any bytes
//! give tiles inside the image or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() < 16 {
        return;
    }
    let key = u64::from_le_bytes([
        data[0], data[1], data[2], data[3], data[4], data[5], data[6], data[7],
    ]);
    let width = u32::from_le_bytes([data[8], data[9], data[10], data[11]]) % 4096;
    let height = u32::from_le_bytes([data[12], data[13], data[14], data[15]]) % 4096;
    let frame = rta::split::Region::full(width, height);
    if let Ok(tiles) = rta::checkpoint::parse("fuzz.ckpt", &data[16..], key, width, height, frame)
    {
        for t in tiles {
            assert!(t.x + t.width <= width && t.y + t.height <= height, "a tile outside the image");
            assert_eq!(t.pixels.len(), (t.width * t.height) as usize);
        }
    }
});
