// The layout of a tiled light grid (`tiled_lights.wgsl` writes it; the shading passes read
// it). The screen is cut into TILE x TILE pixel tiles, row by row from the top-left. Each
// tile owns `words_per_tile` consecutive u32 words of the buffer, read as 16-bit slots, low
// half first:
//
// - slot 0: how many light indices the tile lists;
// - slot 1: how many lights touch the tile, saturating at 65535. More than are listed means
//   the tile overflowed: its list holds the lowest-numbered lights only;
// - slots 2 on: the listed indices into the view's light array, in increasing order, so a
//   shading pass adds the listed lights in the same order as a pass that loops over all.

const TILE: u32 = 16u;
const LISTED_SLOT: u32 = 0u;
const TOUCHING_SLOT: u32 = 1u;
const FIRST_INDEX_SLOT: u32 = 2u;

fn tiles_across(width: u32) -> u32 {
    return (width + TILE - 1u) / TILE;
}

fn tile_of(pixel: vec2<u32>, width: u32) -> u32 {
    let t = pixel / TILE;
    return t.y * tiles_across(width) + t.x;
}

// The u32 word that holds `slot` of `tile`.
fn slot_word(tile: u32, slot: u32, words_per_tile: u32) -> u32 {
    return tile * words_per_tile + slot / 2u;
}

// The 16-bit slot `slot` out of the word that holds it.
fn slot_value(word: u32, slot: u32) -> u32 {
    return (word >> (16u * (slot % 2u))) & 0xffffu;
}

// How many indices a tile of `words_per_tile` words can list.
fn list_capacity(words_per_tile: u32) -> u32 {
    return words_per_tile * 2u - FIRST_INDEX_SLOT;
}
