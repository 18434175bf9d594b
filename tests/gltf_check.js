// Runs the Khronos glTF validator on each .glb given; prints a JSON
// report per file and exits 1 when any has an error.
const validator = require('gltf-validator');
const fs = require('fs');
(async () => {
  let bad = 0;
  for (const f of process.argv.slice(2)) {
    const r = await validator.validateBytes(new Uint8Array(fs.readFileSync(f)));
    const msgs = r.issues.messages.filter(m => m.severity === 0).map(m => `${m.code} ${m.pointer || ''} ${m.message}`);
    console.log(JSON.stringify({ file: f, errors: r.issues.numErrors, warnings: r.issues.numWarnings, messages: msgs.slice(0, 10) }));
    if (r.issues.numErrors > 0) bad++;
  }
  process.exit(bad ? 1 : 0);
})().catch(e => { console.error(e); process.exit(2); });
