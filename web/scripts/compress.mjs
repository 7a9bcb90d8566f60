// Writes a .gz beside every text file of dist/ (rotaryd sends it to clients that
// accept gzip) and prints the page weight, raw and gzipped.
import { readdir, readFile, writeFile } from 'node:fs/promises';
import { join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync, constants } from 'node:zlib';

// WEB_DIST: another output directory (as vite build --outDir), as the browser tests take it.
const dist = process.env.WEB_DIST ? resolve(process.env.WEB_DIST) : fileURLToPath(new URL('../dist/', import.meta.url));
const compressible = /\.(js|css|html|svg|json)$/;

async function filesUnder(dir) {
  const out = [];
  for (const entry of await readdir(dir, { withFileTypes: true })) {
    const path = join(dir, entry.name);
    if (entry.isDirectory()) out.push(...(await filesUnder(path)));
    else if (compressible.test(entry.name)) out.push(path);
  }
  return out;
}

let raw = 0;
let gzipped = 0;
for (const path of (await filesUnder(dist)).sort()) {
  const bytes = await readFile(path);
  const gz = gzipSync(bytes, { level: constants.Z_BEST_COMPRESSION });
  await writeFile(`${path}.gz`, gz);
  raw += bytes.length;
  gzipped += gz.length;
  console.log(`${relative(dist, path).padEnd(40)} ${String(bytes.length).padStart(8)} B  ${String(gz.length).padStart(7)} B gzipped`);
}
console.log(`total${' '.repeat(35)} ${String(raw).padStart(8)} B  ${String(gzipped).padStart(7)} B gzipped`);
