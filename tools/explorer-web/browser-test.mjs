// The explorer in a real browser: starts `supershape explore`, drives Debian's Chromium
// (headless, software WebGL) through the page, and checks what a designer would see.
//
//   node browser-test.mjs [path/to/supershape] [output folder]
//
// Every step waits for a condition (a render counter, the URL, an element), never a fixed
// time. Screenshots go to the output folder (default ../../target/explorer-test).
import { spawn } from 'node:child_process';
import { mkdirSync, writeFileSync, readFileSync } from 'node:fs';
import { createInterface } from 'node:readline';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

const binary = process.argv[2] || '../../target/debug/supershape';
const out = process.argv[3] || '../../target/explorer-test';
const TIMEOUT = 60_000;
mkdirSync(out, { recursive: true });

function check(condition, message) {
  if (!condition) throw new Error(message);
  console.log(`ok - ${message}`);
}

/// Starts the server on a free port and resolves with its URL.
function startServer() {
  const server = spawn(binary, ['explore', '--port', '0', '--json'], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    server.on('error', reject);
    server.on('exit', (code) => reject(new Error(`the server exited (${code}) before listening`)));
    createInterface({ input: server.stdout }).once('line', (line) => resolve({ server, url: JSON.parse(line).url }));
  });
}

/// Share of pixels of a PNG that differ from `background` (RGB) by more than 24 in some channel.
function foreground(png, background) {
  const { data } = PNG.sync.read(png);
  let count = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (Math.abs(data[i] - background[0]) > 24 || Math.abs(data[i + 1] - background[1]) > 24 || Math.abs(data[i + 2] - background[2]) > 24) count++;
  }
  return count / (data.length / 4);
}

/// Share of pixels that differ between two same-sized PNGs.
function difference(a, b) {
  const [x, y] = [PNG.sync.read(a), PNG.sync.read(b)];
  if (x.width !== y.width || x.height !== y.height) return 1;
  let count = 0;
  for (let i = 0; i < x.data.length; i += 4) {
    if (Math.abs(x.data[i] - y.data[i]) + Math.abs(x.data[i + 1] - y.data[i + 1]) + Math.abs(x.data[i + 2] - y.data[i + 2]) > 30) count++;
  }
  return count / (x.data.length / 4);
}

/// Points on a superellipsoid with ε1 = 0.5, ε2 = 1, semi-axes `a`, centred at x = `dx`, as
/// .xyz lines (a grid of η, ω: 2400 points).
function superellipsoidPoints(a, dx) {
  const spow = (c, e) => Math.sign(c) * Math.pow(Math.abs(c), e);
  let text = '';
  for (let i = 0; i < 40; i++) {
    for (let j = 0; j < 60; j++) {
      const eta = -Math.PI / 2 + (Math.PI * (i + 0.5)) / 40, omega = -Math.PI + (2 * Math.PI * j) / 60;
      const c = spow(Math.cos(eta), 0.5);
      text += `${a[0] * c * Math.cos(omega) + dx} ${a[1] * c * Math.sin(omega)} ${a[2] * spow(Math.sin(eta), 0.5)}\n`;
    }
  }
  return text;
}

/// Points on a cup: a closed bottom, walls 0.2 thick, open at the top (outer radius 1, height 2).
function cupPoints() {
  let seed = 7; // mulberry32
  const random = () => {
    seed = (seed + 0x6d2b79f5) | 0;
    let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const surfaces = [ // [area, sample(u, v) -> [x, y, z]]
    [2 * Math.PI * 2, (u, v) => [Math.cos(2 * Math.PI * u), Math.sin(2 * Math.PI * u), -1 + 2 * v]],
    [2 * Math.PI * 0.8 * 1.8, (u, v) => [0.8 * Math.cos(2 * Math.PI * u), 0.8 * Math.sin(2 * Math.PI * u), -0.8 + 1.8 * v]],
    [Math.PI, (u, v) => [Math.sqrt(v) * Math.cos(2 * Math.PI * u), Math.sqrt(v) * Math.sin(2 * Math.PI * u), -1]],
    [Math.PI * 0.64, (u, v) => [0.8 * Math.sqrt(v) * Math.cos(2 * Math.PI * u), 0.8 * Math.sqrt(v) * Math.sin(2 * Math.PI * u), -0.8]],
    [Math.PI * 0.36, (u, v) => { const r = Math.sqrt(0.64 + 0.36 * v); return [r * Math.cos(2 * Math.PI * u), r * Math.sin(2 * Math.PI * u), 1]; }],
  ];
  const total = surfaces.reduce((a, [area]) => a + area, 0);
  let text = '';
  for (const [area, at] of surfaces) {
    for (let k = 0; k < Math.round(4000 * area / total); k++) text += at(random(), random()).join(' ') + '\n';
  }
  return text;
}

/// Drops a file of `text` named `name` on the view.
async function drop(page, name, text) {
  const dataTransfer = await page.evaluateHandle(([n, t]) => {
    const transfer = new DataTransfer();
    transfer.items.add(new File([t], n, { type: 'text/plain' }));
    return transfer;
  }, [name, text]);
  await page.dispatchEvent('#stage', 'drop', { dataTransfer });
}

const { server, url } = await startServer();
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  // Software WebGL (no GPU on CI); no background connections (the network is closed).
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
});
const page = await browser.newPage({ viewport: { width: 1400, height: 860 }, acceptDownloads: true });
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
page.setDefaultTimeout(TIMEOUT);

const renders = () => page.evaluate(() => Number(document.body.dataset.renders || 0));
const codeInUrl = () => page.evaluate(() => new URL(location.href).searchParams.get('code'));
/// Waits until the view was redrawn since `n` renders and no request is in flight or pending
/// (a control losing focus may fire a second `change`: the last redraw is the one to check).
const waitRendersAbove = async (n) => {
  await page.waitForFunction((k) => Number(document.body.dataset.renders || 0) > k, n);
  await page.waitForFunction(() => !document.body.dataset.busy);
};
const shot = (selector) => page.locator(selector).screenshot();
const BACKGROUND = [0xf4, 0xf1, 0xec];

try {
  // 1. The page loads and draws the default 3D supershape.
  await page.goto(url);
  await waitRendersAbove(0);
  await page.waitForFunction(() => new URL(location.href).searchParams.get('code'));
  const first = await codeInUrl();
  check(first.startsWith('s3-'), `the default shape is a 3D supershape with its code in the URL (${first})`);
  const a = await shot('#view');
  check(foreground(a, BACKGROUND) > 0.03, `the 3D view is not blank (${(100 * foreground(a, BACKGROUND)).toFixed(1)} % shape)`);
  check(await page.locator('#error').isHidden(), 'no error is shown');
  await page.waitForFunction(() => document.querySelector('#measures td'));
  check((await page.locator('#measures').textContent()).includes('volume'), 'the measures panel shows the volume');

  // 2. Changing a parameter redraws the shape and changes the code.
  let before = await renders();
  await page.locator('#param-r1-n1').fill('0.3');
  await page.locator('#param-r1-n1').dispatchEvent('change');
  await waitRendersAbove(before);
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') !== c, first);
  const second = await codeInUrl();
  const b = await shot('#view');
  check(second !== first, `the code follows the parameter (${first} → ${second})`);
  check(difference(a, b) > 0.01, `the rendering changed (${(100 * difference(a, b)).toFixed(1)} % of pixels)`);

  // The wireframe toggle redraws without asking the server.
  await page.check('#wireframe');
  const wire = await shot('#view');
  check(difference(b, wire) > 0.01, `wireframe changes the rendering (${(100 * difference(b, wire)).toFixed(1)} %)`);
  await page.uncheck('#wireframe');

  // A slider moved with the keyboard updates live.
  before = await renders();
  await page.locator('#param-twist-range').focus();
  for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowRight');
  await waitRendersAbove(before);
  const third = await codeInUrl();
  check(third !== second, `dragging the twist slider updates the shape (${third})`);

  // 3. Nine variations, each drawn.
  await page.click('#variations');
  await page.waitForFunction(() => document.querySelectorAll('#variations-grid .cell[data-ready]').length === 9);
  const thumbnails = await page.evaluate(() => [...document.querySelectorAll('#variations-grid canvas')].map((c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let ink = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 230 || d[i + 1] < 230 || d[i + 2] < 230) ink++;
    return ink / (d.length / 4);
  }));
  check(thumbnails.every((f) => f > 0.01), `all nine thumbnails show a shape (${thumbnails.map((f) => (100 * f).toFixed(0)).join(' ')} %)`);
  const codes = await page.locator('#variations-grid .cell').evaluateAll((cells) => cells.map((c) => c.dataset.code));
  check(new Set(codes).size === 9 && !codes.includes(third), 'the nine variations are distinct and differ from the current shape');

  // 4. Picking one makes it current and offers nine new ones.
  const picked = codes[4];
  before = await renders();
  await page.locator('#variations-grid .cell').nth(4).click();
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') === c, picked);
  await waitRendersAbove(before);
  const c = await shot('#view');
  check(difference(b, c) > 0.005, `the picked variation is drawn (${(100 * difference(b, c)).toFixed(1)} % of pixels changed)`);
  await page.waitForFunction((old) => {
    const cells = [...document.querySelectorAll('#variations-grid .cell[data-ready]')];
    return cells.length === 9 && cells.every((cell) => !old.includes(cell.dataset.code));
  }, codes);
  check(true, 'nine new variations of the picked shape are shown');
  check(await page.inputValue('#code') === picked, 'the code field shows the picked code');

  // 5. History: back to the shape before (by the ← key), forward again.
  await page.locator('#view').click({ position: { x: 5, y: 5 } }); // focus out of any control
  await page.keyboard.press('ArrowLeft');
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') === c, third);
  check(true, 'Back (key ←) returns to the previous shape');
  await page.click('#forward');
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') === c, picked);
  check(true, 'Forward returns to the picked variation');

  // 6. Save to the gallery; a reload restores the shape from the URL and keeps the gallery.
  await page.click('#save');
  await page.waitForFunction((c) => document.querySelector(`#gallery .cell[data-code="${c}"]`), picked);
  check(true, 'the shape is saved in the gallery');
  await page.screenshot({ path: `${out}/explorer.png` });
  await page.reload();
  await waitRendersAbove(0);
  await page.waitForFunction((c) => document.getElementById('code').value === c, picked);
  check(await codeInUrl() === picked, 'a reload restores the shape from the URL');
  check(await page.locator(`#gallery .cell[data-code="${picked}"]`).count() === 1, 'the gallery survives a reload');

  // 7. Export a GLB.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-glb')]);
  await download.saveAs(`${out}/exported.glb`); // .ci/run passes it through the glTF validator
  const glb = readFileSync(`${out}/exported.glb`);
  check(glb.subarray(0, 4).toString() === 'glTF' && download.suggestedFilename().endsWith('.glb'), `GLB export (${download.suggestedFilename()}, ${glb.length} bytes)`);

  // 8. A 2D kind: the flat view with an SVG path.
  before = await renders();
  await page.selectOption('#kind', 'superformula');
  await waitRendersAbove(before);
  await page.waitForFunction(() => (new URL(location.href).searchParams.get('code') || '').startsWith('sf-'));
  check(await page.locator('#view2d path').count() >= 2 && await page.locator('#view').isHidden(), 'a superformula is drawn in the 2D view');
  const flat = await shot('#view2d');
  check(foreground(flat, [255, 255, 255]) > 0.03, `the 2D view is not blank (${(100 * foreground(flat, [255, 255, 255])).toFixed(1)} %)`);
  before = await renders();
  await page.locator('#param-m').fill('7/6');
  await page.locator('#param-m').dispatchEvent('change');
  await waitRendersAbove(before);
  check((await page.inputValue('#param-m')) === '7/6' && await page.locator('#error').isHidden(), 'a rational symmetry m = 7/6 draws');

  // 8b. Another function pair in place of (cos, sin): Jacobi's, its modulus shown only then.
  check(await page.locator('#param-modulus').isHidden(), 'the Jacobi modulus is hidden while the pair is cos/sin');
  const cosSinCode = await codeInUrl();
  before = await renders();
  await page.selectOption('#param-functions', 'jacobi');
  await waitRendersAbove(before);
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') !== c, cosSinCode);
  const jacobiCode = await codeInUrl();
  check(await page.locator('#param-modulus').isVisible() && await page.locator('#error').isHidden(), `the Jacobi pair draws (${jacobiCode})`);
  before = await renders();
  await page.locator('#param-modulus').fill('0.9');
  await page.locator('#param-modulus').dispatchEvent('change');
  await waitRendersAbove(before);
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') !== c, jacobiCode);
  const modulusCode = await codeInUrl();
  // The browser's own Back and Forward walk the page's history.
  await page.goBack();
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') === c, jacobiCode);
  await page.waitForFunction(() => document.getElementById('param-modulus').value === '0.7');
  check(true, "the browser's Back returns to the previous shape (modulus 0.7)");
  await page.goForward();
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') === c, modulusCode);
  await page.waitForFunction(() => document.getElementById('param-modulus').value === '0.9');
  check(true, "the browser's Forward returns to modulus 0.9");
  await page.reload();
  await waitRendersAbove(0);
  await page.waitForFunction((c) => document.getElementById('code').value === c, modulusCode);
  check(await page.inputValue('#param-functions') === 'jacobi' && await page.inputValue('#param-modulus') === '0.9', 'the URL reopens the Jacobi pair');
  before = await renders();
  await page.selectOption('#param-functions', 'cos_sin');
  await waitRendersAbove(before);

  // 9. A bad value shows a readable error, not a broken page.
  before = await renders();
  await page.locator('#param-n1').fill('0');
  await page.locator('#param-n1').dispatchEvent('change');
  await waitRendersAbove(before);
  const message = await page.locator('#error').textContent();
  check(await page.locator('#error').isVisible() && message.includes('n1'), `n1 = 0 is reported: "${message}"`);

  // 10. Fit a point cloud dropped on the view.
  await drop(page, 'scan.xyz', superellipsoidPoints([1, 0.7, 0.4], 0.5));
  await page.waitForFunction(() => !document.getElementById('fit-section').hidden);
  await page.waitForFunction(() => (new URL(location.href).searchParams.get('code') || '').startsWith('sq-'));
  const fitText = await page.locator('#fit').textContent();
  check(fitText.includes('eps1') && fitText.includes('2400'), 'a dropped cloud is fitted and its parameters shown');
  const eps1 = Number(await page.inputValue('#param-eps1'));
  check(Math.abs(eps1 - 0.5) < 0.05, `the fitted ε1 is ${eps1} (truth 0.5)`);
  check(await page.locator('#error').isHidden(), 'no error after the fit');

  // 11. A cloud of two parts, abstracted: two parts listed, each can be made current.
  await page.selectOption('#fit-parts', 'many');
  await drop(page, 'two.xyz', superellipsoidPoints([0.6, 0.6, 0.3], 0) + superellipsoidPoints([0.3, 0.3, 0.8], 2.5));
  await page.waitForFunction(() => document.querySelectorAll('#fit tr.part').length >= 2);
  const partCount = await page.locator('#fit tr.part').count();
  check(partCount === 2, `a two-part cloud is abstracted into ${partCount} parts`);
  const beforePart = await codeInUrl();
  await page.locator('#fit tr.part').nth(1).click();
  await page.waitForFunction((c) => new URL(location.href).searchParams.get('code') !== c, beforePart);
  check((await codeInUrl()).startsWith('sq-'), 'clicking the second part makes it the current shape');
  await page.screenshot({ path: `${out}/abstraction.png` });
  // The set as one file: a GLB with a node per part, and a scene code whose link reopens both.
  const [partsDownload] = await Promise.all([page.waitForEvent('download'), page.click('#parts-glb')]);
  await partsDownload.saveAs(`${out}/parts.glb`); // .ci/run passes it through the glTF validator
  const partsGlb = readFileSync(`${out}/parts.glb`);
  const gltf = JSON.parse(partsGlb.subarray(20, 20 + partsGlb.readUInt32LE(12)).toString());
  check(gltf.nodes.length === 2 && gltf.scenes[0].nodes.length === 2, `the parts export as one GLB with ${gltf.nodes.length} nodes`);
  await page.click('#parts-scene');
  await page.waitForFunction(() => !document.getElementById('parts-link').hidden);
  const setLink = await page.getAttribute('#parts-link', 'href');
  check(new URL(setLink).searchParams.get('code').startsWith('cs-'), `the set has a scene code (${new URL(setLink).searchParams.get('code')})`);
  await page.goto(setLink);
  await page.waitForFunction(() => document.querySelectorAll('#fit tr.part').length === 2);
  check(true, 'the scene code link reopens both parts');

  // A cup's cloud, abstracted: its hollow is listed (and drawn) as a subtracted part.
  await page.selectOption('#fit-parts', 'many');
  await drop(page, 'cup.xyz', cupPoints());
  await page.waitForFunction(() => [...document.querySelectorAll('#fit tr.part td:first-child')].some((td) => td.textContent.startsWith('subtracted')), null, { timeout: 60000 });
  const cupRows = await page.locator('#fit tr.part td:first-child').allTextContents();
  check(cupRows.join(',') === 'part 1,subtracted 1', `a cup is abstracted as its body less its hollow: ${cupRows.join(', ')}`);
  check(await page.locator('#error').isHidden(), 'no error after drawing the parts and the subtracted one');
  // The carved set exports as one solid and as a scene code whose link reopens both lists.
  const [carvedDownload] = await Promise.all([page.waitForEvent('download'), page.click('#parts-glb')]);
  await carvedDownload.saveAs(`${out}/carved.glb`); // validated by .ci/run too
  const carvedGlb = readFileSync(`${out}/carved.glb`);
  const carvedGltf = JSON.parse(carvedGlb.subarray(20, 20 + carvedGlb.readUInt32LE(12)).toString());
  check(carvedGltf.nodes.length === 1 && carvedGltf.nodes[0].name === 'carved solid', 'the cup exports as one carved solid');
  await page.click('#parts-scene');
  await page.waitForFunction(() => !document.getElementById('parts-link').hidden);
  await page.goto(await page.getAttribute('#parts-link', 'href'));
  await page.waitForFunction(() => document.querySelectorAll('#fit tr.part').length === 2);
  const reopenedRows = await page.locator('#fit tr.part td:first-child').allTextContents();
  check(reopenedRows.join(',') === 'part 1,subtracted 1', `the cup's scene code link reopens its part and hollow: ${reopenedRows.join(', ')}`);
  await page.screenshot({ path: `${out}/cup.png` });

  // 11a. A bent cloud fitted as one tapered or bent superquadric: its bend is shown and set.
  const bent = superellipsoidPoints([0.3, 0.3, 1.2], 0).trim().split('\n').map((line) => {
    const [x, y, z] = line.split(' ').map(Number), k = 0.8, g = k * z;
    return `${x * Math.cos(g) + (1 - Math.cos(g)) / k} ${y} ${Math.sin(g) / k - x * Math.sin(g)}`;
  }).join('\n');
  await page.selectOption('#fit-parts', 'one-deformed');
  await drop(page, 'bent.xyz', bent);
  await page.waitForFunction(() => document.getElementById('fit').textContent.includes('bend'));
  const bend = Number(await page.inputValue('#param-bend'));
  check(Math.abs(bend - 0.8) < 0.08, `a bent cloud is fitted bent: bend ${bend} (truth 0.8)`);
  await page.selectOption('#fit-parts', 'one');

  // 11b. A dropped 2D outline: the superformula fitted to it becomes the current curve, drawn
  // over the outline's points.
  let star = '';
  for (let k = 0; k < 500; k++) {
    const phi = 2 * Math.PI * k / 500, u = 5 * phi / 4;
    const r = Math.pow(Math.pow(Math.abs(Math.cos(u)), 7) + Math.pow(Math.abs(Math.sin(u)), 7), -1 / 2);
    star += `${(r * Math.cos(phi) + 1).toFixed(6)} ${(r * Math.sin(phi)).toFixed(6)}\n`;
  }
  await drop(page, 'starfish.xy', star);
  await page.waitForFunction(() => (new URL(location.href).searchParams.get('code') || '').startsWith('sf-'));
  await page.waitForFunction(() => document.querySelector('#view2d .outline-points') !== null);
  check(Number(await page.inputValue('#param-m')) === 5, 'a dropped outline is fitted: m = 5 and its points are drawn over the curve');
  await page.screenshot({ path: `${out}/outline.png` });
  // The same outline with three C-points chosen: the current shape becomes a C-point curve.
  await page.selectOption('#fit-outline-model', 'cpoints=3');
  await drop(page, 'starfish.xy', star);
  await page.waitForFunction(() => (new URL(location.href).searchParams.get('code') || '').startsWith('cp-'));
  check((await page.locator('#fit').textContent()).includes('cpoints'), 'an outline fitted with three C-points becomes a C-point curve');
  // A rose (k = 3, turned by its phase δ = 0.7) with the rose model chosen: k and δ are set.
  let rose = '';
  for (let k = 0; k < 600; k++) {
    const t = 2 * Math.PI * k / 600, r = Math.cos(3 * t + 0.7);
    rose += `${(r * Math.cos(t)).toFixed(6)} ${(r * Math.sin(t)).toFixed(6)}\n`;
  }
  await page.selectOption('#fit-outline-model', 'rose=true');
  await drop(page, 'rose.xy', rose);
  await page.waitForFunction(() => document.getElementById('fit').textContent.includes('rose_k'));
  const [roseK, rosePhase] = [await page.inputValue('#param-k'), Number(await page.inputValue('#param-phase'))];
  check(roseK === '3' && Math.abs(rosePhase - 0.7) < 1e-3, `a dropped rose is fitted: k ${roseK}, phase ${rosePhase} (truth 3, 0.7)`);
  await page.selectOption('#fit-outline-model', 'superformula');

  // 12. A new kind starts from its defaults, whatever was edited before.
  const startKind = async (kind, prefix) => {
    await page.selectOption('#kind', kind);
    await page.waitForFunction((p) => (new URL(location.href).searchParams.get('code') || '').startsWith(p), prefix);
  };
  await startKind('supertoroid', 'st-');
  before = await renders();
  await page.locator('#param-scale-0').fill('2.5');
  await page.locator('#param-scale-0').dispatchEvent('change');
  await waitRendersAbove(before);
  await startKind('superellipsoid', 'sq-');
  await startKind('supertoroid', 'st-');
  check(await page.inputValue('#param-scale-0') === '1', 'a kind chosen again starts from its defaults');

  // 13. A C-point curve: drawn flat, a C-point added, one edited, and the URL reopens it.
  await startKind('cpoints', 'cp-');
  check(await page.locator('fieldset.cpoint').count() === 2 && await page.locator('#view2d path').count() >= 2, 'a C-point curve starts with two C-points and draws');
  before = await renders();
  await page.click('#cpoints-add');
  await waitRendersAbove(before);
  check(await page.locator('fieldset.cpoint').count() === 3 && await page.locator('#error').isHidden(), 'a C-point is added in the widest gap');
  before = await renders();
  await page.locator('#param-cpoints-2-n1').fill('0.6');
  await page.locator('#param-cpoints-2-n1').dispatchEvent('change');
  await waitRendersAbove(before);
  before = await renders();
  await page.selectOption('#param-transition', 'hermite');
  await waitRendersAbove(before);
  // One function pair for every C-point, edited once.
  before = await renders();
  await page.selectOption('#param-cpoints-0-functions', 'jacobi');
  await waitRendersAbove(before);
  check(await page.locator('#param-cpoints-0-modulus').isVisible() && await page.locator('#error').isHidden(), 'a C-point curve takes Jacobi\'s pair at every C-point');
  // Drag the second C-point 20° further around the curve.
  const handle = page.locator('#view2d .cpoint-handle').nth(1);
  check(await page.locator('#view2d .cpoint-handle').count() === 3, 'the C-points are drawn on the curve');
  const angleBefore = Number(await page.inputValue('#param-cpoints-1-angle'));
  const box = await handle.boundingBox();
  const target = await page.evaluate(([x, y]) => {
    const svg = document.getElementById('view2d');
    const ctm = svg.getScreenCTM();
    const origin = new DOMPoint(0, 0).matrixTransform(ctm);
    const t = -20 * Math.PI / 180; // screen y points down: a negative turn is counter-clockwise
    const [dx, dy] = [x - origin.x, y - origin.y];
    return [origin.x + dx * Math.cos(t) - dy * Math.sin(t), origin.y + dx * Math.sin(t) + dy * Math.cos(t)];
  }, [box.x + box.width / 2, box.y + box.height / 2]);
  before = await renders();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(target[0], target[1], { steps: 8 });
  await page.mouse.up();
  await waitRendersAbove(before);
  const angleAfter = Number(await page.inputValue('#param-cpoints-1-angle'));
  check(Math.abs(angleAfter - angleBefore - 20) < 2, `dragging a C-point moves it around the curve (${angleBefore}° → ${angleAfter}°)`);
  const cpointCode = await codeInUrl();
  check(cpointCode.startsWith('cp-') && await page.locator('#error').isHidden(), `an edited C-point curve has a code (${cpointCode})`);
  await page.reload();
  await waitRendersAbove(0);
  await page.waitForFunction((c) => document.getElementById('code').value === c, cpointCode);
  check(await page.locator('fieldset.cpoint').count() === 3 && await page.inputValue('#param-cpoints-2-n1') === '0.6'
    && await page.inputValue('#param-transition') === 'hermite' && Number(await page.inputValue('#param-cpoints-1-angle')) === angleAfter
    && await page.inputValue('#param-cpoints-0-functions') === 'jacobi',
  'the URL reopens the same C-point curve');
  await page.screenshot({ path: `${out}/cpoints.png` });

  // 14. A sweep: a kind of its own, along a line, then a helix with a different end section.
  await startKind('sweep', 'sw-');
  check(await page.locator('#view').isVisible() && await page.locator('#error').isHidden(), 'a sweep draws in the 3D view');
  before = await renders();
  await page.selectOption('#param-path', 'helix');
  await waitRendersAbove(before);
  check(await page.locator('#param-pitch').isVisible() && await page.locator('#param-length').isHidden(), 'a helix shows its radius, pitch and turns');
  before = await renders();
  await page.check('#param-end-on');
  await waitRendersAbove(before);
  before = await renders();
  await page.locator('#param-end-n1').fill('6');
  await page.locator('#param-end-n1').dispatchEvent('change');
  await waitRendersAbove(before);
  const sweepCode = await codeInUrl();
  check(sweepCode.startsWith('sw-') && await page.locator('#error').isHidden(), `a helical sweep into another section has a code (${sweepCode})`);
  await page.screenshot({ path: `${out}/sweep.png` });
  await page.reload();
  await waitRendersAbove(0);
  await page.waitForFunction((c) => document.getElementById('code').value === c, sweepCode);
  check(await page.inputValue('#param-path') === 'helix' && await page.inputValue('#param-end-n1') === '6', 'the URL reopens the same sweep');

  // 15. A 3D supershape whose cross-section is a C-point curve: symmetry 6 on one side, 3 on the other.
  await startKind('supershape3d', 's3-');
  before = await renders();
  await page.selectOption('#param-r1-kind', 'cpoints');
  await waitRendersAbove(before);
  check(await page.locator('#param-r1-cpoints-1-m').isVisible() && await page.locator('#error').isHidden(), 'a factor becomes a C-point curve of the same shape');
  before = await renders();
  await page.locator('#param-r1-cpoints-1-m').fill('3');
  await page.locator('#param-r1-cpoints-1-m').dispatchEvent('change');
  await waitRendersAbove(before);
  const factorCode = await codeInUrl();
  check(factorCode.startsWith('s3-') && await page.locator('#error').isHidden(), `a C-point cross-section has a code (${factorCode})`);
  await page.screenshot({ path: `${out}/cpoint-factor.png` });
  await page.reload();
  await waitRendersAbove(0);
  await page.waitForFunction((c) => document.getElementById('code').value === c, factorCode);
  check(await page.inputValue('#param-r1-kind') === 'cpoints' && await page.inputValue('#param-r1-cpoints-1-m') === '3', 'the URL reopens the C-point cross-section');
  before = await renders();
  await page.selectOption('#param-r1-kind', 'superformula');
  await waitRendersAbove(before);
  check(await page.locator('#param-r1-n1').isVisible() && await page.locator('#error').isHidden(), 'a C-point factor turns back into a superformula');

  check(pageErrors.length === 0, `no script errors${pageErrors.length ? `: ${pageErrors.join('; ')}` : ''}`);
  console.log(`all checks passed; screenshot: ${out}/explorer.png`);
} catch (error) {
  await page.screenshot({ path: `${out}/failure.png` }).catch(() => {});
  console.error(`not ok - ${error.message}\n(page errors: ${pageErrors.join('; ') || 'none'}; screenshot ${out}/failure.png)`);
  process.exitCode = 1;
} finally {
  await browser.close();
  server.kill();
}
