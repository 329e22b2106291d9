//! Renders split across processes: `render --shard I/N` runs every N-th tile of the launch grid
//! (`DispatchOptions::shard`) and writes those tiles of the output texture to a shard file;
//! `dxr-run merge` checks that the shards belong to one run and assembles the image.
//!
//! A shard file (`.dxrs`) is one line of JSON (the [`ShardHeader`]), a newline, then the texel
//! words of the shard's tiles in tile order, each tile row by row, little-endian.

use crate::{Run, RunError};
use dxr_runtime::{ElemScalar, ElemType, Texture};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What a shard file says about itself, so that shards of different runs are not merged.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ShardHeader {
    /// Always `"dxr-run shard"`.
    pub format: String,
    /// The layout version (1).
    pub version: u32,
    /// FNV-1a of the run file (after `--set`), the shader sources and the launch size, in hex.
    pub run: String,
    /// The output texture's size.
    pub width: u32,
    /// The output texture's size.
    pub height: u32,
    /// The cell one tile index covers: a dispatch tile, or a compute launch's thread group.
    pub cell: [u32; 2],
    /// This shard, from 0.
    pub shard: u32,
    /// How many shards the render was split into.
    pub shards: u32,
    /// The texel type: `float`, `int` or `uint`.
    pub scalar: String,
    /// Components per texel.
    pub components: u8,
}

const FORMAT: &str = "dxr-run shard";

/// The hash a shard's header carries: FNV-1a 64 over everything that decides the image.
pub fn run_hash(run: &Run, launch: [u32; 3]) -> String {
    let mut h = crate::fnv::Fnv1a::new();
    // Each part ends with a byte no UTF-8 text holds, so parts cannot run into each other.
    let mut eat = |bytes: &[u8]| {
        h.write(bytes);
        h.write(&[0xff]);
    };
    eat(run.source.as_bytes());
    eat(run.shader_text.as_bytes());
    for (p, t) in &run.more_shaders {
        eat(p.to_string_lossy().as_bytes());
        eat(t.as_bytes());
    }
    for d in launch {
        eat(&d.to_le_bytes());
    }
    format!("{:016x}", h.finish())
}

/// The rectangles `(x, y, w, h)` of the texture that tile indices `k ≡ shard (mod shards)`
/// cover, in index order (cells row by row, as the dispatch numbers tiles and groups).
pub fn shard_cells(header: &ShardHeader) -> Vec<(u32, u32, u32, u32)> {
    let [cw, ch] = header.cell;
    let (cw, ch) = (cw.max(1), ch.max(1));
    let cols = header.width.div_ceil(cw);
    let rows = header.height.div_ceil(ch);
    let mut out = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            let k = r as u64 * cols as u64 + c as u64;
            if k % header.shards.max(1) as u64 != header.shard as u64 {
                continue;
            }
            let (x, y) = (c * cw, r * ch);
            out.push((x, y, cw.min(header.width - x), ch.min(header.height - y)));
        }
    }
    out
}

fn scalar_name(s: ElemScalar) -> Option<&'static str> {
    match s {
        ElemScalar::Float => Some("float"),
        ElemScalar::Int => Some("int"),
        ElemScalar::Uint => Some("uint"),
        _ => None,
    }
}

/// The header of shard `shard` of `shards` of `texture`.
pub fn header(
    run_hash: String,
    texture: &Texture,
    cell: [u32; 2],
    shard: u32,
    shards: u32,
) -> Result<ShardHeader, RunError> {
    let scalar = scalar_name(texture.texel.scalar).ok_or_else(|| {
        RunError::RunFile(format!(
            "--shard: the output texture's texels are {:?}; shards hold float, int or uint texels",
            texture.texel.scalar
        ))
    })?;
    if texture.layers != 1 {
        return Err(RunError::RunFile(
            "--shard: the output must be one 2D image".into(),
        ));
    }
    Ok(ShardHeader {
        format: FORMAT.into(),
        version: 1,
        run: run_hash,
        width: texture.width,
        height: texture.height,
        cell,
        shard,
        shards,
        scalar: scalar.into(),
        components: texture.texel.components,
    })
}

/// The bytes of a shard file: the header line, then the shard's tiles of `texture`.
pub fn shard_bytes(h: &ShardHeader, texture: &Texture) -> Vec<u8> {
    let mut out = serde_json::to_vec(h).expect("a header serialises");
    out.push(b'\n');
    let comps = h.components as usize;
    for (x, y, w, hh) in shard_cells(h) {
        for row in y..y + hh {
            let start = (row as usize * h.width as usize + x as usize) * comps;
            for word in &texture.data[start..start + w as usize * comps] {
                out.extend_from_slice(&word.to_le_bytes());
            }
        }
    }
    out
}

fn read_shard(path: &Path) -> Result<(ShardHeader, Vec<u32>), RunError> {
    let bad = |why: String| RunError::RunFile(format!("{}: {why}", path.display()));
    let bytes = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
    let nl = bytes
        .iter()
        .position(|b| *b == b'\n')
        .ok_or_else(|| bad("not a dxr-run shard (no header line)".into()))?;
    let h: ShardHeader = serde_json::from_slice(&bytes[..nl])
        .map_err(|e| bad(format!("not a dxr-run shard ({e})")))?;
    if h.format != FORMAT || h.version != 1 {
        return Err(bad(format!(
            "not a dxr-run shard of version 1 ({} {})",
            h.format, h.version
        )));
    }
    let body = &bytes[nl + 1..];
    let want: usize = shard_cells(&h)
        .iter()
        .map(|(_, _, w, hh)| (*w * *hh) as usize * h.components as usize * 4)
        .sum();
    if body.len() != want || h.shard >= h.shards {
        return Err(bad(format!(
            "the shard is damaged: {} bytes of texels where its header needs {want}",
            body.len()
        )));
    }
    let words = body
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    Ok((h, words))
}

/// Reads the shards of one render and assembles its output texture. Refuses shards of
/// different runs, sizes or splits, a shard given twice, and a missing shard.
pub fn merge_shards(paths: &[&Path]) -> Result<Texture, RunError> {
    let mut parts = Vec::new();
    for p in paths {
        parts.push((p, read_shard(p)?));
    }
    let Some((first_path, (first, _))) = parts.first() else {
        return Err(RunError::Usage("merge: no shards given".into()));
    };
    let first = first.clone();
    let mut seen = vec![None; first.shards as usize];
    for (p, (h, _)) in &parts {
        let same = |a: &ShardHeader| ShardHeader {
            shard: 0,
            ..a.clone()
        };
        if same(h) != same(&first) {
            let what = if h.run != first.run {
                "another run (its run file, shaders or launch size differ)".to_string()
            } else {
                format!(
                    "another split or image ({} of {} shards, {}×{}, cells {:?}; {} has {} of {}, {}×{}, cells {:?})",
                    h.shard + 1, h.shards, h.width, h.height, h.cell,
                    first_path.display(), first.shard + 1, first.shards, first.width, first.height, first.cell
                )
            };
            return Err(RunError::RunFile(format!(
                "{} is a shard of {what}; every shard must come from the same render",
                p.display()
            )));
        }
        if let Some(other) = seen[h.shard as usize].replace(p) {
            return Err(RunError::RunFile(format!(
                "{} and {} are both shard {} of {}",
                other.display(),
                p.display(),
                h.shard + 1,
                h.shards
            )));
        }
    }
    if let Some(missing) = seen.iter().position(Option::is_none) {
        return Err(RunError::RunFile(format!(
            "shard {} of {} is missing",
            missing + 1,
            first.shards
        )));
    }
    let scalar = match first.scalar.as_str() {
        "float" => ElemScalar::Float,
        "int" => ElemScalar::Int,
        _ => ElemScalar::Uint,
    };
    let mut tex = Texture::new(
        first.width,
        first.height,
        ElemType {
            scalar,
            components: first.components,
        },
    );
    let comps = first.components as usize;
    for (_, (h, words)) in &parts {
        let mut at = 0;
        for (x, y, w, hh) in shard_cells(h) {
            for row in y..y + hh {
                let start = (row as usize * h.width as usize + x as usize) * comps;
                let n = w as usize * comps;
                tex.data[start..start + n].copy_from_slice(&words[at..at + n]);
                at += n;
            }
        }
    }
    Ok(tex)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cells_of_all_shards_tile_the_image_once() {
        for shards in [1u32, 2, 3, 4, 7] {
            let mut covered = vec![0u8; 37 * 23];
            for shard in 0..shards {
                let h = ShardHeader {
                    format: FORMAT.into(),
                    version: 1,
                    run: String::new(),
                    width: 37,
                    height: 23,
                    cell: [16, 16],
                    shard,
                    shards,
                    scalar: "float".into(),
                    components: 4,
                };
                for (x, y, w, hh) in shard_cells(&h) {
                    for yy in y..y + hh {
                        for xx in x..x + w {
                            covered[(yy * 37 + xx) as usize] += 1;
                        }
                    }
                }
            }
            assert!(covered.iter().all(|c| *c == 1), "{shards} shards");
        }
    }
}
