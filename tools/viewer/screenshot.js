#!/usr/bin/env node
// Opens a3syn's report.html from disk in headless Chromium (Debian's, through puppeteer-core),
// waits for the 3D viewer to load its models and writes a screenshot of the viewer's canvas.
// Usage: node screenshot.js REPORT.html OUT.png [solved|initial] [--mask]
// Exit 0 when the page loaded with no console error, 1 otherwise (every error is printed).
'use strict';
const path = require('path');
const puppeteer = require('puppeteer-core');

async function main() {
  const args = process.argv.slice(2).filter((a) => a !== '--mask');
  const mask = process.argv.includes('--mask');
  const [page_path, out, pose = 'solved'] = args;
  if (!page_path || !out) {
    console.error('usage: node screenshot.js REPORT.html OUT.png [solved|initial] [--mask]');
    return 2;
  }
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    // No GPU in the test machines: WebGL through SwiftShader.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--allow-file-access-from-files'],
  });
  const errors = [];
  try {
    const page = await browser.newPage();
    page.on('console', (m) => {
      if (m.type() === 'error') errors.push('console: ' + m.text());
      else console.log('page ' + m.type() + ': ' + m.text());
    });
    page.on('pageerror', (e) => errors.push('page error: ' + e.message));
    page.on('requestfailed', (r) => errors.push('request failed: ' + r.url()));
    const url = 'file://' + path.resolve(page_path) + (mask ? '#mask' : '');
    await page.goto(url, {waitUntil: 'load'});
    await page.waitForFunction('window.a3synViewer && window.a3synViewer.ready || ' +
                               'document.getElementById("a3syn-viewer-status").textContent.includes(":")',
                               {timeout: 60000});
    const ready = await page.evaluate('!!(window.a3synViewer && window.a3synViewer.ready)');
    if (!ready) errors.push('viewer: ' + await page.evaluate(
        'document.getElementById("a3syn-viewer-status").textContent'));
    else {
      await page.evaluate((p) => window.a3synViewer.show(p), pose);
      const canvas = await page.$('#a3syn-viewer canvas');
      await canvas.screenshot({path: out});
    }
  } finally {
    await browser.close();
  }
  for (const e of errors) console.error(e);
  return errors.length ? 1 : 0;
}

main().then((code) => process.exit(code), (e) => {
  console.error(String(e && e.stack || e));
  process.exit(1);
});
