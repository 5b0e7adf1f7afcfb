//! Narrows a Mach-O dylib's export trie to the FMI functions and renews its ad-hoc signature.
//!
//! zig's Mach-O linker ignores `-exported_symbols_list`, so a zig-linked dylib also exports a few
//! Rust and linker symbols (`rust_eh_personality`, fmi-sys's `callback_log`, `__mh_dylib_header`).
//! dyld and `dlsym` look symbols up in the export trie only, so rewriting the trie in place
//! restricts what the library exports. The trie lies in `__LINKEDIT`, which the code signature
//! hashes, so the signature's page hashes are recomputed afterwards (an ad-hoc signature has no
//! certificate: the CodeDirectory's hashes are all there is to it).

use std::collections::BTreeMap;

use sha2::{Digest, Sha256};

const MH_MAGIC_64: u32 = 0xfeed_facf;
const LC_CODE_SIGNATURE: u32 = 0x1d;
const LC_DYLD_INFO: u32 = 0x22;
const LC_DYLD_INFO_ONLY: u32 = 0x8000_0022;
const LC_DYLD_EXPORTS_TRIE: u32 = 0x8000_0033;
const CSMAGIC_EMBEDDED_SIGNATURE: u32 = 0xfade_0cc0;
const CSMAGIC_CODEDIRECTORY: u32 = 0xfade_0c02;
const CS_HASHTYPE_SHA256: u8 = 2;

fn u32_le(bytes: &[u8], at: usize) -> Result<u32, String> {
    bytes
        .get(at..at + 4)
        .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .ok_or_else(|| format!("Mach-O truncated at byte {at}"))
}

fn u32_be(bytes: &[u8], at: usize) -> Result<u32, String> {
    bytes
        .get(at..at + 4)
        .map(|b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
        .ok_or_else(|| format!("code signature truncated at byte {at}"))
}

fn uleb(bytes: &[u8], at: &mut usize) -> Result<u64, String> {
    let (mut value, mut shift) = (0u64, 0u32);
    loop {
        let byte = *bytes.get(*at).ok_or("export trie truncated")?;
        *at += 1;
        if shift > 63 {
            return Err("export trie: ULEB128 too long".into());
        }
        value |= u64::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            return Ok(value);
        }
        shift += 7;
    }
}

fn push_uleb(out: &mut Vec<u8>, mut value: u64) {
    loop {
        let byte = (value & 0x7f) as u8;
        value >>= 7;
        if value == 0 {
            out.push(byte);
            return;
        }
        out.push(byte | 0x80);
    }
}

/// Where the export trie and the code signature lie in the file.
struct Layout {
    trie: (usize, usize),
    signature: Option<(usize, usize)>,
}

fn layout(bytes: &[u8]) -> Result<Layout, String> {
    if u32_le(bytes, 0)? != MH_MAGIC_64 {
        return Err("not a 64-bit little-endian Mach-O file".into());
    }
    let ncmds = u32_le(bytes, 16)?;
    let (mut at, mut trie, mut signature) = (32usize, None, None);
    for _ in 0..ncmds {
        let (cmd, size) = (u32_le(bytes, at)?, u32_le(bytes, at + 4)? as usize);
        let field = |offset: usize| u32_le(bytes, at + offset).map(|v| v as usize);
        match cmd {
            LC_DYLD_INFO | LC_DYLD_INFO_ONLY => trie = Some((field(40)?, field(44)?)),
            LC_DYLD_EXPORTS_TRIE => trie = Some((field(8)?, field(12)?)),
            LC_CODE_SIGNATURE => signature = Some((field(8)?, field(12)?)),
            _ => {}
        }
        if size < 8 {
            return Err(format!("load command at byte {at} has size {size}"));
        }
        at += size;
    }
    let trie = trie.ok_or("no export trie (LC_DYLD_INFO or LC_DYLD_EXPORTS_TRIE)")?;
    if trie.0 + trie.1 > bytes.len() {
        return Err("export trie lies outside the file".into());
    }
    Ok(Layout { trie, signature })
}

/// Every exported name with its terminal payload (flags, address, ...), as stored.
fn read_trie(trie: &[u8]) -> Result<BTreeMap<String, Vec<u8>>, String> {
    let mut exports = BTreeMap::new();
    let mut pending = vec![(0usize, Vec::<u8>::new())];
    let mut visited = 0usize;
    while let Some((node, prefix)) = pending.pop() {
        visited += 1;
        if visited > trie.len() {
            return Err("export trie has a cycle".into());
        }
        let mut at = node;
        let terminal_size = uleb(trie, &mut at)? as usize;
        if terminal_size > 0 {
            let payload = trie
                .get(at..at + terminal_size)
                .ok_or("export trie: terminal past the end")?;
            let name = String::from_utf8(prefix.clone()).map_err(|e| e.to_string())?;
            exports.insert(name, payload.to_vec());
            at += terminal_size;
        }
        let children = *trie.get(at).ok_or("export trie truncated")?;
        at += 1;
        for _ in 0..children {
            let end = trie[at..]
                .iter()
                .position(|&b| b == 0)
                .ok_or("export trie: unterminated edge")?;
            let mut name = prefix.clone();
            name.extend_from_slice(&trie[at..at + end]);
            at += end + 1;
            pending.push((uleb(trie, &mut at)? as usize, name));
        }
    }
    Ok(exports)
}

/// A name (its bytes) with its terminal payload.
type Entry<'a> = (&'a [u8], &'a [u8]);
/// A laid-out node: its payload, and its edges as (label, index of the child node).
type FlatNode = (Option<Vec<u8>>, Vec<(Vec<u8>, usize)>);

/// A trie node: the payload if a name ends here, and edges to children by label.
#[derive(Default)]
struct Node {
    payload: Option<Vec<u8>>,
    children: Vec<(Vec<u8>, Node)>,
}

fn build_node(entries: &[Entry]) -> Node {
    let mut node = Node::default();
    let mut rest: Vec<Entry> = Vec::new();
    for &(name, payload) in entries {
        if name.is_empty() {
            node.payload = Some(payload.to_vec());
        } else {
            rest.push((name, payload));
        }
    }
    // Group by first byte; each group's edge is its longest common prefix.
    let mut groups: BTreeMap<u8, Vec<Entry>> = BTreeMap::new();
    for (name, payload) in rest {
        groups.entry(name[0]).or_default().push((name, payload));
    }
    for group in groups.into_values() {
        let first = group[0].0;
        let common = group.iter().fold(first.len(), |n, (name, _)| {
            n.min(first.iter().zip(*name).take_while(|(a, b)| a == b).count())
        });
        let tails: Vec<Entry> = group.iter().map(|(n, p)| (&n[common..], *p)).collect();
        node.children
            .push((first[..common].to_vec(), build_node(&tails)));
    }
    node
}

/// Nodes in pre-order, each as (payload, [(label, child index)]).
fn flatten(node: &Node, out: &mut Vec<FlatNode>) -> usize {
    let index = out.len();
    out.push((node.payload.clone(), Vec::new()));
    for (label, child) in &node.children {
        let child_index = flatten(child, out);
        out[index].1.push((label.clone(), child_index));
    }
    index
}

fn write_trie(exports: &BTreeMap<String, Vec<u8>>) -> Vec<u8> {
    let entries: Vec<Entry> = exports
        .iter()
        .map(|(n, p)| (n.as_bytes(), p.as_slice()))
        .collect();
    let mut nodes = Vec::new();
    flatten(&build_node(&entries), &mut nodes);
    // A child's offset is a ULEB128 whose length depends on the layout: lay out until stable.
    let mut offsets = vec![0usize; nodes.len()];
    loop {
        let mut out = Vec::new();
        let mut placed = Vec::with_capacity(nodes.len());
        for (payload, children) in &nodes {
            placed.push(out.len());
            match payload {
                Some(p) => {
                    push_uleb(&mut out, p.len() as u64);
                    out.extend_from_slice(p);
                }
                None => out.push(0),
            }
            out.push(children.len() as u8);
            for (label, child) in children {
                out.extend_from_slice(label);
                out.push(0);
                push_uleb(&mut out, offsets[*child] as u64);
            }
        }
        if placed == offsets {
            return out;
        }
        offsets = placed;
    }
}

/// Recomputes the page hashes of every SHA-256 CodeDirectory in the signature blob.
fn resign(bytes: &mut [u8], signature: (usize, usize)) -> Result<(), String> {
    let (start, _) = signature;
    if u32_be(bytes, start)? != CSMAGIC_EMBEDDED_SIGNATURE {
        return Err("LC_CODE_SIGNATURE does not point at an embedded signature".into());
    }
    let count = u32_be(bytes, start + 8)?;
    let mut renewed = 0;
    for i in 0..count as usize {
        let blob = start + u32_be(bytes, start + 12 + 8 * i + 4)? as usize;
        if u32_be(bytes, blob)? != CSMAGIC_CODEDIRECTORY {
            continue;
        }
        let hash_offset = u32_be(bytes, blob + 16)? as usize;
        let code_slots = u32_be(bytes, blob + 28)? as usize;
        let code_limit = u32_be(bytes, blob + 32)? as usize;
        let (hash_size, hash_type, page_shift) =
            (bytes[blob + 36], bytes[blob + 37], bytes[blob + 39]);
        if hash_type != CS_HASHTYPE_SHA256 || hash_size != 32 {
            return Err(format!(
                "CodeDirectory hash type {hash_type} is not SHA-256"
            ));
        }
        let page = 1usize << page_shift;
        if code_limit > start || code_slots != code_limit.div_ceil(page) {
            return Err("CodeDirectory does not cover the file up to its signature".into());
        }
        for slot in 0..code_slots {
            let digest = Sha256::digest(&bytes[slot * page..((slot + 1) * page).min(code_limit)]);
            let at = blob + hash_offset + slot * 32;
            bytes
                .get_mut(at..at + 32)
                .ok_or("CodeDirectory hash slot outside the file")?
                .copy_from_slice(&digest);
        }
        renewed += 1;
    }
    if renewed == 0 {
        return Err("the code signature has no CodeDirectory".into());
    }
    Ok(())
}

/// Keeps exactly `keep` (C names, without Mach-O's leading underscore) in the export trie.
pub fn restrict_exports(bytes: &mut [u8], keep: &[&str]) -> Result<(), String> {
    let Layout { trie, signature } = layout(bytes)?;
    let (offset, size) = trie;
    let mut exports = read_trie(&bytes[offset..offset + size])?;
    let wanted: Vec<String> = keep.iter().map(|k| format!("_{k}")).collect();
    if let Some(missing) = wanted.iter().find(|w| !exports.contains_key(*w)) {
        return Err(format!("{missing} is not exported by the dylib"));
    }
    exports.retain(|name, _| wanted.contains(name));
    let new_trie = write_trie(&exports);
    if new_trie.len() > size {
        return Err("the narrowed export trie is larger than the original".into());
    }
    let region = &mut bytes[offset..offset + size];
    region.fill(0);
    region[..new_trie.len()].copy_from_slice(&new_trie);
    match signature {
        Some(signature) => resign(bytes, signature),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_trie_reads_back_with_its_payloads() {
        let exports: BTreeMap<String, Vec<u8>> =
            ["_fmi2DoStep", "_fmi2DeSerializeFMUstate", "_fmi2D", "_x"]
                .iter()
                .enumerate()
                .map(|(i, n)| (n.to_string(), vec![0, 0x80 + i as u8, 0x01]))
                .collect();
        assert_eq!(read_trie(&write_trie(&exports)).unwrap(), exports);
    }

    #[test]
    fn uleb_round_trips() {
        for value in [0u64, 1, 127, 128, 300, 1 << 40] {
            let mut out = Vec::new();
            push_uleb(&mut out, value);
            let mut at = 0;
            assert_eq!(uleb(&out, &mut at).unwrap(), value);
            assert_eq!(at, out.len());
        }
    }
}
