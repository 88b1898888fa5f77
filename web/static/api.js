// The REST and WebSocket API (docs/web-api.md "Security"). The token comes from the URL lcnp serve
// printed (?token=T), is kept in sessionStorage (this tab only) and dropped from the address bar, and
// is sent as a header on every request; only the WebSocket carries it in its query (a browser cannot
// set headers on the upgrade).
const TOKEN_KEY = 'lcnp-token';
export const token = (() => {
  const u = new URL(location.href);
  const fromUrl = u.searchParams.get('token');
  if (fromUrl !== null) {
    sessionStorage.setItem(TOKEN_KEY, fromUrl);
    u.searchParams.delete('token');  // not left in the history, bookmarks or screenshots
    history.replaceState(null, '', u);
  }
  return sessionStorage.getItem(TOKEN_KEY) || '';
})();

function authHeaders() {
  return token ? { Authorization: 'Bearer ' + token } : {};
}

/** A URL carrying the token in the query: for the WebSocket only (HTTP requests use the header). */
export function withToken(path) {
  if (!token) return path;
  return path + (path.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token);
}

/** fetch → JSON; throws an Error carrying the server's {"error"} message and the status. */
export async function call(method, path, body) {
  const opts = { method, headers: { ...authHeaders() } };
  if (body !== undefined) {
    opts.headers['Content-Type'] = 'application/json';
    opts.body = JSON.stringify(body);
  }
  const r = await fetch(path, opts);
  const text = await r.text();
  let j = null;
  try { j = text ? JSON.parse(text) : null; } catch (e) { j = null; }
  if (!r.ok) {
    const err = new Error((j && j.error) || r.statusText || 'HTTP ' + r.status);
    err.status = r.status;
    throw err;
  }
  return j;
}

/** Opens the session's state stream; onState(state) per update, onReply(msg) for command results. */
export function openStream(id, onState, onReply, onClose) {
  const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
  const ws = new WebSocket(proto + '//' + location.host + withToken('/api/sessions/' + id + '/ws'));
  ws.onmessage = (ev) => {
    let m;
    try { m = JSON.parse(ev.data); } catch (e) { return; }
    if (m.type === 'state') onState(m.state);
    else onReply(m);
  };
  ws.onclose = () => onClose && onClose();
  return ws;
}

/** fetch → Response (any body), with the token header; throws like call() on an error status. */
export async function fetchOk(path) {
  const r = await fetch(path, { headers: authHeaders(), cache: 'no-store' });
  if (!r.ok) {
    let msg = r.statusText || 'HTTP ' + r.status;
    try { msg = (await r.json()).error || msg; } catch (e) { /* not JSON */ }
    const err = new Error(msg);
    err.status = r.status;
    throw err;
  }
  return r;
}

/** fetch → Blob (images), with the token header. */
export async function fetchBlob(path) {
  return (await fetchOk(path)).blob();
}
