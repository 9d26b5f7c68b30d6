#!/usr/bin/env node
// Khronos glTF-Validator (npm gltf-validator, pinned in package.json) over
// one or more glTF / GLB files, printed as a compact JSON summary.
//
// usage: node validate.js [--full] FILE [FILE...]
//
// One file: one JSON object on stdout.  Several files: one JSON object per
// line, in the order given.  Each object is
//   {"file": ..., "numErrors": N, "numWarnings": N, "numInfos": N,
//    "numHints": N, "truncated": bool,
//    "issues": [{"code": ..., "severity": 0..3, "pointer": "/..."
//                or "offset": N, "message": ...}, ...]}
// (severity 0 error, 1 warning, 2 info, 3 hint), or, when the validator
// cannot even start on the bytes (e.g. "could not detect glTF format"),
//   {"file": ..., "exception": "..."}.
// --full adds the validator's whole report as "report".
//
// External resources (buffers, images) are read relative to the asset's own
// folder, after percent-decoding; a URI that resolves outside that folder is
// not read (the validator then reports IO_ERROR on it), so an output that
// leans on files next to its input cannot pass by accident.  data: URIs are
// decoded by the validator itself.
//
// Exit status: 0 every file produced a report (whatever it says), 1 at least
// one file could not be read or validated at all, 2 usage error.
'use strict';

const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  process.stderr.write('validate.js: npm package gltf-validator is missing: ' +
                       'run "npm ci" (or "npm install") in ' + __dirname + '\n');
  process.exit(2);
}

function loader(assetPath) {
  const root = path.dirname(path.resolve(assetPath));
  return (uri) => new Promise((resolve, reject) => {
    let rel;
    try {
      rel = decodeURIComponent(uri);
    } catch (e) {
      reject('cannot percent-decode URI ' + JSON.stringify(uri));
      return;
    }
    const full = path.resolve(root, rel);
    const inside = path.relative(root, full);
    if (path.isAbsolute(rel) || inside.startsWith('..') || path.isAbsolute(inside)) {
      reject('URI ' + JSON.stringify(uri) + ' resolves outside the asset folder');
      return;
    }
    fs.readFile(full, (err, data) => {
      if (err) reject(err.toString());
      else resolve(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    });
  });
}

async function validateFile(file, full) {
  let bytes;
  try {
    bytes = fs.readFileSync(file);
  } catch (e) {
    return { file, exception: 'cannot read: ' + e.message };
  }
  let report;
  try {
    report = await validator.validateBytes(
      new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength), {
        uri: path.basename(file),
        maxIssues: 0,
        writeTimestamp: false,
        externalResourceFunction: loader(file),
      });
  } catch (e) {
    return { file, exception: String(e) };
  }
  const iss = report.issues || {};
  const out = {
    file,
    numErrors: iss.numErrors || 0,
    numWarnings: iss.numWarnings || 0,
    numInfos: iss.numInfos || 0,
    numHints: iss.numHints || 0,
    truncated: !!iss.truncated,
    issues: (iss.messages || []).map((m) => {
      const o = { code: m.code, severity: m.severity };
      if (m.pointer !== undefined) o.pointer = m.pointer;
      if (m.offset !== undefined) o.offset = m.offset;
      o.message = m.message;
      return o;
    }),
  };
  if (full) out.report = report;
  return out;
}

async function main() {
  const args = process.argv.slice(2);
  let full = false;
  const files = [];
  for (const a of args) {
    if (a === '--full') full = true;
    else if (a === '-h' || a === '--help') {
      process.stdout.write('usage: node validate.js [--full] FILE [FILE...]\n');
      return 0;
    } else files.push(a);
  }
  if (files.length === 0) {
    process.stderr.write('usage: node validate.js [--full] FILE [FILE...]\n');
    return 2;
  }
  let status = 0;
  for (const f of files) {
    const r = await validateFile(f, full);
    if (r.exception !== undefined) status = 1;
    process.stdout.write((files.length === 1 && !full
      ? JSON.stringify(r, null, 1) : JSON.stringify(r)) + '\n');
  }
  return status;
}

main().then((s) => { process.exitCode = s; },
            (e) => { process.stderr.write('validate.js: ' + e + '\n'); process.exitCode = 1; });
