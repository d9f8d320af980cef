// page_state.js: what the page's address asks for, and how the page reports what it shows.
//
// The address can set the state the head is drawn in (links to an expression, and the test that
// screenshots the page in a headless browser):
//   ?target=NAME&weight=W   morph target NAME at weight W (1 without weight; repeat the pair)
//   ?clip=N&t=SECONDS       clip N (0-based, or its name) paused at SECONDS
// Once the head is drawn in that state, <html> gets data-status="ready" and data-report, a JSON
// object {targets, clips, errors, warnings}: the morph target names, the clips (name, duration)
// and what the page logged (index.html collects it from the start). On failure data-status is
// "error". A headless browser's --dump-dom shows both.

/** The state the address asks for: {targets: [{name, weight}], clip: string|null, time}. */
export function readRequest(search) {
  const query = new URLSearchParams(search);
  const weights = query.getAll('weight');
  const targets = query.getAll('target').map((name, i) => ({
    name,
    weight: i < weights.length ? Number(weights[i]) : 1,
  }));
  return {
    targets,
    clip: query.has('clip') ? query.get('clip') : null,
    time: Number(query.get('t') ?? 0),
  };
}

function log() {
  return window.headcloneLog ?? { errors: [], warnings: [] };
}

/** Marks the page as drawn: `report` gets the page's errors and warnings added. */
export function reportReady(report) {
  const root = document.documentElement;
  root.dataset.report = JSON.stringify({ ...report, ...log() });
  root.dataset.status = log().errors.length ? 'error' : 'ready';
}

/** Shows `message` in the panel and marks the page as failed. */
export function reportError(message) {
  const element = document.getElementById('message');
  element.textContent = message;
  element.classList.add('error');
  log().errors.push(message);
  const root = document.documentElement;
  root.dataset.report = JSON.stringify(log());
  root.dataset.status = 'error';
}
