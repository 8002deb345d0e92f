# rt
