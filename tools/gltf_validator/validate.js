// Runs the Khronos glTF validator on one file and fails on any error.
// usage: node validate.js FILE.glb
const fs = require('fs');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) {
  console.error('usage: node validate.js FILE.glb');
  process.exit(2);
}
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {maxIssues: 50})
    .then((report) => {
      const issues = report.issues;
      console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
                  `${issues.numInfos} infos, ${issues.numHints} hints`);
      for (const m of issues.messages) {
        if (m.severity <= 1) console.log(`  [${m.severity === 0 ? 'error' : 'warning'}] ${m.code} ${m.pointer || ''}: ${m.message}`);
      }
      process.exit(issues.numErrors === 0 ? 0 : 1);
    })
    .catch((error) => {
      console.error(`${file}: validator failed: ${error}`);
      process.exit(1);
    });
