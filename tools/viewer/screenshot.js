#!/usr/bin/env node
// Opens a3syn's report.html from disk in headless Chromium (Debian's, through puppeteer-core),
// waits for the 3D viewer to load its models and writes screenshots of the viewer's canvas
// into OUTDIR: mask_solved.png and mask_initial.png (the page's #mask mode: the object alone,
// white on black, before and after the pose toggle) and lit.png (the page as a person sees it).
// Usage: node screenshot.js REPORT.html OUTDIR
// Exit 0 when every load finished with no console error, 1 otherwise (every error printed).
'use strict';
const path = require('path');
const puppeteer = require('puppeteer-core');

async function main() {
  const [report, outdir] = process.argv.slice(2);
  if (!report || !outdir) {
    console.error('usage: node screenshot.js REPORT.html OUTDIR');
    return 2;
  }
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    // No GPU on the test machines: WebGL through SwiftShader.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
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
    const shoot = async (hash, shots) => {
      await page.goto('file://' + path.resolve(report) + hash, {waitUntil: 'load'});
      // Reload so a change of hash alone really starts the page again.
      await page.reload({waitUntil: 'load'});
      await page.waitForFunction(
          '(window.a3synViewer && window.a3synViewer.ready) || ' +
              'document.getElementById("a3syn-viewer-status").textContent.includes(":")',
          {timeout: 120000});
      if (!(await page.evaluate('!!(window.a3synViewer && window.a3synViewer.ready)'))) {
        errors.push('viewer: ' +
                    await page.evaluate('document.getElementById("a3syn-viewer-status").textContent'));
        return;
      }
      for (const [pose, file] of shots) {
        await page.evaluate((p) => window.a3synViewer.show(p), pose);
        const canvas = await page.$('#a3syn-viewer canvas');
        await canvas.screenshot({path: path.join(outdir, file)});
      }
    };
    await shoot('#mask', [['solved', 'mask_solved.png'], ['initial', 'mask_initial.png']]);
    await shoot('', [['solved', 'lit.png']]);
  } finally {
    await browser.close();
  }
  for (const e of errors) console.error(e);
  return errors.length ? 1 : 0;
}

main().then((code) => process.exit(code), (e) => {
  console.error(String((e && e.stack) || e));
  process.exit(1);
});
