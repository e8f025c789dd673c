#!/usr/bin/env node
// Usage: node validate.js FILE.glb|FILE.gltf [MORE FILES...]
// Prints the validator's issue counts as JSON, one line per file (with "file" when several
// are given), and exits 1 when it reports any error in any file.
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: validate.js FILE [MORE FILES...]');
  process.exit(2);
}

function validate(file) {
  const data = new Uint8Array(fs.readFileSync(file));
  return validator
    .validateBytes(data, {
      uri: path.basename(file),
      externalResourceFunction: (uri) =>
        new Promise((resolve, reject) => {
          fs.readFile(path.join(path.dirname(file), decodeURIComponent(uri)), (err, d) =>
            err ? reject(err.toString()) : resolve(new Uint8Array(d)));
        }),
    })
    .then((report) => {
      const errors = report.issues.messages.filter((m) => m.severity === 0);
      const summary = {
        errors: report.issues.numErrors,
        warnings: report.issues.numWarnings,
        infos: report.issues.numInfos,
        messages: report.issues.messages.slice(0, 20),
      };
      console.log(JSON.stringify(files.length > 1 ? { file, ...summary } : summary));
      return errors.length > 0 || report.issues.numErrors > 0;
    });
}

(async () => {
  let failed = false;
  for (const file of files) failed = (await validate(file)) || failed;
  process.exit(failed ? 1 : 0);
})().catch((e) => {
  console.error(String(e));
  process.exit(2);
});
