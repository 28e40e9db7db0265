// SHA-256 of file bytes, lower-case hex: how a project recognises the rig it was made with (WebCrypto, in the
// browser and in Node 20 alike).
export async function sha256Hex(data: ArrayBuffer | Uint8Array): Promise<string> {
  const digest = await crypto.subtle.digest('SHA-256', data as BufferSource);
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}
