#!/usr/bin/env node
// decode-candump.js: decodes a `candump -L` log with canboatjs (@canboat/canboatjs, pinned in
// package.json), the third-party NMEA 2000 reference decoder of compass-gateway's tests.
//
//   node tools/n2k/decode-candump.js [FILE]        (no FILE or "-": read stdin)
//
// Input: `candump -L` lines, "(1700000000.000000) can0 09F11223#00B27AFF7FFF7FFD" (canboatjs's
// "candump3" format: exactly three space-separated parts, uppercase or lowercase hex). Blank lines
// and lines starting with '#' are skipped.
//
// Output, one JSON object per line on stdout, in input order of completion:
//   {"pgn":127250,"src":35,"dst":255,"prio":2,"fields":{...},"id":"vesselHeading"}
//       one per decoded PGN: a single frame, or a fast packet once its last frame arrived.
//       `fields` is what canboatjs decoded (camelCase ids, SI units: rad, rad/s, s; lookups by
//       name; not-available fields are left out). `id` is canboat's definition id (for
//       proprietary PGNs of an unknown manufacturer the generic fallback, e.g.
//       "0xff000xffffManufacturerProprietarySingleFrameNonAddressed"). Proprietary PGNs come
//       through (FromPgn option returnNonMatches).
//   {"undecoded":"<line>"}
//       for every input line canboatjs did not decode: unparsable lines, frames it rejected, and
//       fast-packet frames of a packet that never completed (reported at the end of input).
// Exit status 0 (the caller decides what undecoded lines mean); 2 when FILE cannot be read.
//
// Known canboatjs 3.20 quirk: it reads the repeating fields of a fast packet to the end of the
// last frame (its 0xFF padding, then 7 zero bytes) instead of the packet's declared length, so a
// 126464 PGN list may end with extra {"pgn":0} / {"pgn":65535} entries; ignore entries past the
// number you sent.
'use strict'

const fs = require('fs')
const readline = require('readline')
const { FromPgn } = require('@canboat/canboatjs')
const { parseCanIdStr } = require('@canboat/canboatjs/dist/canId')

const parser = new FromPgn({ returnNonMatches: true, createPGNObjects: false })
parser.on('warning', () => {}) // reported per line below instead
parser.on('error', () => {})

// Frames of fast packets still being assembled, by "src/pgn": their lines, so that lines of a
// packet that never completes (or that canboatjs drops) can be reported as undecoded.
const pending = new Map()

function out(obj) {
  process.stdout.write(JSON.stringify(obj) + '\n')
}

function keyOf(line) {
  const m = /^\(\S+\)\s+\S+\s+([0-9A-Fa-f]{8})#/.exec(line)
  if (!m) return undefined
  const id = parseCanIdStr(m[1])
  return `${id.src}/${id.pgn}`
}

function flush(key) {
  for (const l of pending.get(key) || []) out({ undecoded: l })
  pending.delete(key)
}

function handle(line) {
  if (line.trim() === '' || line.startsWith('#')) return
  let error
  let result
  try {
    result = parser.parseString(line, (err, res) => {
      if (err) error = err
      if (res) result = res
    })
  } catch (e) {
    error = e
  }
  const key = keyOf(line)
  if (result) {
    if (key !== undefined) pending.delete(key) // its frames made this packet
    out({
      pgn: result.pgn,
      src: result.src,
      dst: result.dst,
      prio: result.prio,
      fields: result.fields,
      id: result.id
    })
    return
  }
  if (error || key === undefined) {
    if (key !== undefined) flush(key) // canboatjs dropped the partial packet
    out({ undecoded: line })
    return
  }
  // No result and no error: a frame of a fast packet that is not complete yet.
  if (!pending.has(key)) pending.set(key, [])
  pending.get(key).push(line)
}

function main() {
  const file = process.argv[2]
  let input = process.stdin
  if (file !== undefined && file !== '-') {
    try {
      fs.accessSync(file, fs.constants.R_OK)
    } catch (e) {
      process.stderr.write(`decode-candump.js: cannot read ${file}: ${e.message}\n`)
      process.exit(2)
    }
    input = fs.createReadStream(file)
  }
  const rl = readline.createInterface({ input, crlfDelay: Infinity })
  rl.on('line', handle)
  rl.on('close', () => {
    for (const key of [...pending.keys()]) flush(key)
  })
}

main()
