// The dashboard's actions as a user does them: Debian's Chromium, driven by puppeteer-core
// (this folder), fills the job list's form with a scenario file and clicks "Create job",
// or opens a job's page and clicks its Cancel or Retry button. It prints one JSON line of
// what the page showed; dashboard_browser_test.py checks that against the server over gRPC.
//
//   node tools/browser/dashboard_clicks.mjs --chromium PATH --base URL create FILE [LABEL]
//       -> {"jobId": "j…", "hash": "#/jobs/j…", "state": "…"}    (or {"error": "…"}: the form's message)
//   node tools/browser/dashboard_clicks.mjs --chromium PATH --base URL click JOB_ID job-cancel|job-retry
//       -> {"buttons": [...before], "state": "…after", "buttonsAfter": [...], "actionResult": "…"}
//   … --screenshot PNG   saves the page after the action
//
// Exit status 0 when the action was done and the page answered, 1 otherwise (the cause on
// stderr). Waits are bounded (WAIT_MS): a page that never answers fails, it does not hang.
import puppeteer from "puppeteer-core";

const WAIT_MS = 30000;

function parseArgs(argv) {
  const opts = { positional: [] };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === "--chromium" || a === "--base" || a === "--screenshot") opts[a.slice(2)] = argv[++i];
    else opts.positional.push(a);
  }
  if (!opts.chromium || !opts.base || opts.positional.length < 2) {
    throw new Error("usage: dashboard_clicks.mjs --chromium PATH --base URL create FILE [LABEL] | click JOB_ID BUTTON_ID");
  }
  return opts;
}

const buttonsOf = (page) => page.$$eval("#job-actions button", (bs) => bs.map((b) => b.id));
const stateOf = (page) => page.$eval("#job-state", (e) => e.textContent.trim());

// The job list's form: choose the file, type the label, click the button; the page then
// routes to the new job (app.js newJobForm) or shows the server's error beside the button.
async function create(page, base, file, label) {
  await page.goto(base + "#/", { waitUntil: "load" });
  const input = await page.waitForSelector("#new-job-file", { timeout: WAIT_MS });
  await input.uploadFile(file);
  if (label) await page.type("#new-job-label", label);
  await page.click("#new-job-submit");
  await page.waitForFunction(
    () => location.hash.startsWith("#/jobs/") || document.getElementById("new-job-result")?.textContent.trim(),
    { timeout: WAIT_MS });
  const hash = await page.evaluate(() => location.hash);
  if (!hash.startsWith("#/jobs/")) {
    return { error: await page.$eval("#new-job-result", (e) => e.textContent.trim()) };
  }
  await page.waitForSelector("#job-state", { timeout: WAIT_MS });
  return { jobId: hash.slice("#/jobs/".length), hash, state: await stateOf(page) };
}

// A job page's button: click it; the page re-renders (app.js jobActions: route()) with the
// job's new state, or shows the server's refusal beside the buttons.
async function click(page, base, jobId, buttonId) {
  await page.goto(base + "#/jobs/" + jobId, { waitUntil: "load" });
  await page.waitForSelector("#job-state", { timeout: WAIT_MS });
  const buttons = await buttonsOf(page);
  if (!buttons.includes(buttonId)) return { buttons, error: `no button ${buttonId} on the page` };
  const before = await stateOf(page);
  // Done when the page has shown the job again after the server answered (app.js marks
  // <body data-last-action="VERB ID">), or shows the server's refusal.
  const verb = buttonId.replace(/^job-/, "");
  await page.click("#" + buttonId);
  await page.waitForFunction(
    (mark) => document.body.dataset.lastAction === mark || document.getElementById("job-action-result")?.textContent.trim(),
    { timeout: WAIT_MS }, `${verb} ${jobId}`);
  const actionResult = await page.$eval("#job-action-result", (e) => e.textContent.trim()).catch(() => "");
  const cancelRequested = await page.$("#job-cancel-requested").then((e) => e !== null);
  return { buttons, stateBefore: before, state: await stateOf(page), buttonsAfter: await buttonsOf(page), cancelRequested, actionResult };
}

async function main() {
  const opts = parseArgs(process.argv.slice(2));
  const browser = await puppeteer.launch({
    executablePath: opts.chromium, headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--no-first-run", "--window-size=1280,1700"],
    defaultViewport: { width: 1280, height: 1700 },
  });
  try {
    const page = await browser.newPage();
    page.setDefaultTimeout(WAIT_MS);
    const pageErrors = [];
    page.on("pageerror", (e) => pageErrors.push(String(e)));
    const [verb, ...rest] = opts.positional;
    let out;
    if (verb === "create") out = await create(page, opts.base, rest[0], rest[1]);
    else if (verb === "click") out = await click(page, opts.base, rest[0], rest[1]);
    else throw new Error(`unknown action ${verb}`);
    if (opts.screenshot) await page.screenshot({ path: opts.screenshot, fullPage: false });
    out.pageErrors = pageErrors;
    process.stdout.write(JSON.stringify(out) + "\n");
  } finally {
    await browser.close();
  }
}

main().catch((e) => {
  process.stderr.write(`dashboard_clicks: ${e.stack || e}\n`);
  process.exit(1);
});
