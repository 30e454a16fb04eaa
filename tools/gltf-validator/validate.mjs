// Validates GLB files with the Khronos glTF-Validator; exits non-zero if any has an error
// or a warning. Usage: node validate.mjs FILE.glb...
import validator from 'gltf-validator';
import fs from 'fs';

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.glb...');
  process.exit(2);
}
let bad = 0;
for (const file of files) {
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)));
  const { numErrors, numWarnings } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings`);
  for (const m of report.issues.messages.slice(0, 10)) {
    console.log(`  ${m.code} ${m.pointer ?? ''} ${m.message}`);
  }
  if (numErrors + numWarnings > 0) bad++;
}
console.log(`glTF-Validator: ${files.length - bad} of ${files.length} files valid`);
process.exit(bad ? 1 : 0);
