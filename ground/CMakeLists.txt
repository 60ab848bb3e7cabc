# alight-ground (added below)
