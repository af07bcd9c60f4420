// build.mjs — makes build/replay_template.html: replay.in.html with three.js and the addons it uses inlined, so that
// the page vkc writes from it (vkc::writeReplayHtml()) opens from disk (file://) with no server and no network.
//
// Chromium refuses module imports of other files from a file:// page, so every module (three.core.js,
// three.module.js, GLTFLoader.js, OrbitControls.js and what they import, and the page's own app module) becomes a
// <script type="text/plain" data-vkc-module="KEY">, its import specifiers rewritten to @@vkcmod:KEY@@; the page's
// loader turns them into blob: URLs, dependencies first, and imports the app. three.js's licence is kept at the top.
// Run by the setup script after `npm ci` (npm run build); no argument.
import { readFileSync, writeFileSync, mkdirSync, existsSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const threeDir = join(here, 'node_modules', 'three');
const fail = (msg) => { console.error(`replay build: ${msg}`); process.exit(1); };
if (!existsSync(join(threeDir, 'package.json'))) fail(`${threeDir} missing: run npm ci in ${here} first`);

const threeVersion = JSON.parse(readFileSync(join(threeDir, 'package.json'), 'utf8')).version;
const template = readFileSync(join(here, 'replay.in.html'), 'utf8');
const appMatch = template.match(/<script type="text\/plain" data-vkc-module="app">([\s\S]*?)<\/script>/);
if (!appMatch) fail('replay.in.html has no <script type="text/plain" data-vkc-module="app">');

// A bare or relative specifier -> the file it names inside the three package.
function resolveSpecifier(spec, fromFile) {
  if (spec === 'three') return join(threeDir, 'build', 'three.module.js');
  if (spec.startsWith('three/addons/')) return join(threeDir, 'examples', 'jsm', spec.slice('three/addons/'.length));
  if (spec.startsWith('./') || spec.startsWith('../')) {
    if (!fromFile) fail(`the app module imports '${spec}': only 'three' and 'three/addons/...' can be inlined`);
    return resolve(dirname(fromFile), spec);
  }
  fail(`cannot inline the import '${spec}'${fromFile ? ` of ${relative(threeDir, fromFile)}` : ''}`);
}

// Import and export-from statements at the start of a line (JSDoc examples start with ' * ' and are left alone).
const importRe = /^(\s*(?:import|export)\b[^;'"]*?\bfrom\s*|\s*import\s*)(['"])([^'"\n]+)\2/gm;

const modules = new Map();  // key -> rewritten source, dependencies first (insertion order)
function addModule(key, source, file) {
  if (modules.has(key)) return;
  modules.set(key, null);  // mark as in progress (three's modules have no cycles; a cycle would fail below)
  const rewritten = source.replace(importRe, (all, head, quote, spec) => {
    const target = resolveSpecifier(spec, file);
    if (!existsSync(target)) fail(`${spec} (from ${file ? relative(threeDir, file) : 'the app'}) -> ${target} missing`);
    const depKey = relative(threeDir, target);
    if (modules.get(depKey) === null) fail(`import cycle through ${depKey}`);
    addModule(depKey, readFileSync(target, 'utf8'), target);
    return `${head}${quote}@@vkcmod:${depKey}@@${quote}`;
  });
  if (/<\/script/i.test(rewritten)) fail(`${key} holds '</script', which cannot be inlined in a <script> element`);
  modules.delete(key);
  modules.set(key, rewritten);
}
addModule('app', appMatch[1], null);

const licence = readFileSync(join(threeDir, 'LICENSE'), 'utf8').replace(/--/g, '- -');
let blocks = `<!-- three.js ${threeVersion} (https://threejs.org), inlined from the npm package; its licence:\n${licence}-->\n`;
for (const [key, source] of modules) {
  if (key === 'app') continue;
  blocks += `<script type="text/plain" data-vkc-module="${key}">${source}</script>\n`;
}
let out = template.replace('<!--VKC_THREE_MODULES-->', () => blocks)
  .replace(appMatch[0], () => `<script type="text/plain" data-vkc-module="app">${modules.get('app')}</script>`)
  .replace(/@@VKC_THREE_VERSION@@/g, threeVersion);
mkdirSync(join(here, 'build'), { recursive: true });
writeFileSync(join(here, 'build', 'replay_template.html'), out);
console.log(`replay build: build/replay_template.html (three.js ${threeVersion}, ${modules.size - 1} modules, ` +
            `${(out.length / 1e6).toFixed(2)} MB)`);
